// How far the centre of mass (COM) can go over the left foot with the soles flat on the default one-axis ankles
// (the foot one body on ankle_angle alone), from the body's kinematics only (posesAt; no simulation is stepped):
// with a flat sole and no subtalar joint the shank, and with it the thigh (the knee a hinge), stays upright in the
// frontal plane, so the hip centre cannot move sideways over the foot; only the trunk's lean (lumbar bending),
// the pelvis's list (each hip's adduction equal to it, the legs upright) and the lifted leg's adduction move the
// COM. With both soles flat the pelvis cannot list (its hips stay at the legs' heights), so before a lift only
// the trunk leans. Prints, per preset: the sole, the body's weight and the roll moment a flat sole can take (the
// weight times the sole's half width), the COM's distance medial of the left sole's centre line for trunk leans
// with both soles flat, the lean that brings it QP_LIFT_MARGIN inside the sole's inner edge (where the
// whole-body QP lifts a foot), and the same distance on the left foot alone (right hip 45 deg, knee -60 deg) for
// pelvis lists, leans and right-hip adductions.
// Run: npx tsx scripts/bench-lateral-reach.ts
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { QP_LIFT_MARGIN } from '../src/control/poseController.ts';
import { parseModel } from '../src/model/load.ts';
import { transformPoint } from '../src/model/math/transform.ts';
import { soleOf } from '../src/model/ragdoll/colliders.ts';
import { poseCoordinates } from '../src/model/ragdoll/poseCoordinates.ts';
import { posesAt } from '../src/model/ragdoll/spec.ts';
import { Simulation } from '../src/sim/simulation.ts';

const model = parseModel(
  JSON.parse(readFileSync(fileURLToPath(new URL('../public/muscles.json', import.meta.url)), 'utf8')),
);
const DEG = Math.PI / 180;
const print = (line: string) => process.stdout.write(`${line}\n`);
const cm = (m: number) => (100 * m).toFixed(1);

for (const preset of ['seed', 'opensim'] as const) {
  const sim = await Simulation.create(model, { preset, pelvis: 'free' });
  const spec = sim.spec;
  const sole = soleOf(spec, 'l');
  /** The COM's distance medial (+z, toward the right foot) of the left sole's centre line at these coordinates, m. */
  const medial = (q: Record<string, number>): number => {
    const poses = posesAt(model, spec, q);
    let mass = 0;
    let z = 0;
    spec.bodies.forEach((b, i) => {
      mass += b.mass.mass;
      z += b.mass.mass * transformPoint(poses[i]!, b.mass.com).z;
    });
    const centre = transformPoint(poses[sole.body]!, {
      x: 0.5 * (sole.heel + sole.toe),
      y: sole.y,
      z: sole.z,
    });
    return z / mass - centre.z;
  };
  const bend = poseCoordinates(model, spec).find((c) => c.name === 'lumbar_bending')!.range;
  const weight = spec.totalMass * sim.gravity;
  print(
    `${preset}: left sole ${cm(sole.toe - sole.heel)} x ${cm(2 * sole.halfWidth)} cm, weight ${weight.toFixed(0)} N, ` +
      `roll moment a flat sole takes +-${(weight * sole.halfWidth).toFixed(0)} N m, lumbar_bending range ` +
      `${(bend[0] / DEG).toFixed(0)}..${(bend[1] / DEG).toFixed(0)} deg`,
  );
  for (const lean of [0, 10, 20, 25, 30, -bend[0] / DEG]) {
    print(
      `  both soles flat, trunk leaned ${lean.toFixed(0)} deg over the left foot: COM ${cm(medial({ lumbar_bending: -lean * DEG }))} cm medial of the sole's centre line`,
    );
  }
  // The lean that puts the COM QP_LIFT_MARGIN inside the inner edge (bisection; the distance falls with the lean).
  const wanted = sole.halfWidth - QP_LIFT_MARGIN;
  let lo = 0;
  let hi = -bend[0];
  if (medial({ lumbar_bending: -hi }) > wanted) {
    print(
      `  both soles flat: the COM comes ${cm(QP_LIFT_MARGIN)} cm inside the sole at no lean within the lumbar's range`,
    );
  } else {
    for (let i = 0; i < 50; i++) {
      const mid = 0.5 * (lo + hi);
      if (medial({ lumbar_bending: -mid }) > wanted) lo = mid;
      else hi = mid;
    }
    print(
      `  both soles flat: the COM ${cm(QP_LIFT_MARGIN)} cm inside the sole's inner edge at a trunk lean of ${(hi / DEG).toFixed(1)} deg`,
    );
  }
  const up = { hip_flexion_r: 45 * DEG, knee_angle_r: -60 * DEG };
  for (const [list, lean, adduction] of [
    [0, 0, 0],
    [10, 0, 0],
    [0, 20, 0],
    [0, 0, 10],
    [10, 20, 10],
    [5, 25, 10],
    [10, 25, 10],
  ] as const) {
    const q = {
      ...up,
      pelvis_list: -list * DEG,
      hip_adduction_l: -list * DEG,
      lumbar_bending: -lean * DEG,
      hip_adduction_r: adduction * DEG,
    };
    print(
      `  on the left foot, the right side of the pelvis up ${list} deg, trunk leaned ${lean} deg, right hip adducted ${adduction} deg: COM ${cm(medial(q))} cm medial`,
    );
  }
  sim.free();
}
