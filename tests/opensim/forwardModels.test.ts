// Agreement with OpenSim 4.6 forward dynamics on models other than gait2392, simulated body for body
// (src/sim/modelSimulation.ts; tests/fixtures/opensim/forward_models.json, scripts/reference/forward_models.py):
// constant excitations from the default pose (or the case's), 2 s, the file's own locks plus each case's
// (gait2354: pelvis, lumbar, subtalar, mtp, as forward.py locks gait2392; the tug of war's blocks, Thelen and
// Millard, and arm26 as their files are; Rajagopal 2016's squat model and Moco's subject_walk_scaled, whose
// knees are screw joints and whose patellae follow couplers; futureTaskSpace's arm of Schutte muscles). Every unheld coordinate's mean over the last 0.5 s,
// sampled every 0.01 s as OpenSim reported it, within the case's bound (deg; mm for translations): the worst
// reached, measured, with a little room. The issue asks for 5 deg and 5 mm.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import type { AnyModel } from '../../src/model/schema.ts';
import { createModelPlant } from '../../src/sim/modelPlant.ts';
import { ModelSimulation } from '../../src/sim/modelSimulation.ts';
import { ReducedSimulation } from '../../src/sim/reducedSimulation.ts';
import { loadFixtureModel, loadRepoMillardModel, loadRepoModel } from '../helpers/model.ts';

interface Case {
  name: string;
  model: string;
  locked: string[];
  initial?: Record<string, number>;
  /** Muscles whose PathWrapSet the generator emptied. */
  unwrapped?: string[];
  excitations: Record<string, number>;
  columns: string[];
  translational: string[];
  /** The file's own locked coordinates. */
  file_locked?: string[];
  /** time, then every coordinate (columns), every 0.01 s. */
  rows?: number[][];
  last_half_second_mean: Record<string, number>;
}
const fixture = JSON.parse(
  readFileSync(fileURLToPath(new URL('../fixtures/opensim/forward_models.json', import.meta.url)), 'utf8'),
) as { opensim_version: string; settings: { duration_s: number }; cases: Case[] };

/**
 * The cases run here and their bounds: degrees for rotations, millimetres for translations (measured worst);
 * `unclamped`: run with limitClamped false, as OpenSim 4.6's forward dynamics runs (a knee of Rajagopal's goes
 * past its range's bound at 0 under its hamstrings and its weight, to -0.17 rad).
 */
const BOUNDS: Readonly<Record<string, { deg: number; mm: number; unclamped?: boolean }>> = {
  // The block on its clamped slider: 0.6 micrometres (muscle2 stronger), 0.05 (muscle1).
  tug_of_war_muscle1: { deg: 0, mm: 0.002 },
  tug_of_war_muscle2: { deg: 0, mm: 0.002 },
  // The same block pulled by Millard2012EquilibriumMuscles (the file's own class): 2.2e-7 mm.
  tug_of_war_millard: { deg: 0, mm: 1e-6 },
  // arm26 over its wrap cylinders and ellipsoids: shoulder 0.120 deg (biceps), 0.081 deg (triceps).
  arm26_biceps: { deg: 0.15, mm: 0 },
  arm26_triceps: { deg: 0.1, mm: 0 },
  // OpenSim at accuracy 1e-6 (its default 1e-3 ended 2.1 deg of hip rotation R away from its own 1e-6 run). Worst:
  // hip rotation R, 1.40 deg (a slow swing OpenSim's hip also makes over the window, -44 to -110 deg; 3.49 against
  // the 1e-3 run).
  gait2354_hamstrings: { deg: 1.5, mm: 0 },
  // Worst: knee R, 0.094 deg (hip rotation R 0.85 against the 1e-3 run).
  gait2354_iliopsoas_soleus: { deg: 0.12, mm: 0 },
  // squatToStand_3dof9musc hung from its foot, its quadriceps (inserted on the patella, which the knee's coupler
  // moves) swinging the knee against the body's weight: knee 0.024 deg (0.021 before the
  // welds were folded: multibodyWorld.ts).
  squat_hung_quadriceps: { deg: 0.03, mm: 0 },
  // The same with the two muscles' wraps removed (in OpenSim and here), straight paths onto the patella: 0.021
  // deg (0.171 while they acted as point forces: modelSimulation.ts).
  squat_hung_quadriceps_unwrapped: { deg: 0.03, mm: 0 },
  // subject_walk_scaled (walker knees, patellae on couplers), pelvis held. Seated (hips held at 90 deg), the
  // right quadriceps lifting the shank from 90 to 60 deg of knee flexion: worst knee L 0.118 deg (without the
  // patella's load carried to the knee through the coupler the knees were 6.9 and 6.0 deg off, the squat 2.8).
  walk_seated_quadriceps: { deg: 0.15, mm: 0, unclamped: true },
  // Standing legs, the right quadriceps: the knee past its range to -44 deg, as OpenSim's goes (its polynomials
  // run on there): worst hip rotation L, 0.34 deg.
  walk_quadriceps: { deg: 0.4, mm: 0, unclamped: true },
  // Standing legs, hamstrings and calf L, hip muscles R: worst hip rotation L, 1.41 deg.
  walk_hamstrings_calf: { deg: 1.5, mm: 0, unclamped: true },
  // futureTaskSpace's right arm on its locked torso, seven Schutte1993Muscle_Deprecated (src/model/muscle/schutte/)
  // over its wraps: elbow flexors against the triceps, the shoulder held: 0.156 deg; anterior and posterior
  // deltoids with the elbow's muscles, the shoulder's flexion free: 0.163 deg (shoulder), elbow 0.085.
  task_space_elbow: { deg: 0.2, mm: 0 },
  task_space_shoulder: { deg: 0.2, mm: 0 },
  // The same arm of the orientation-IK sandbox, Thelen and Schutte muscles mixed, shoulder and forearm held: the
  // elbow flexors against the weight, held at 5 deg: 0.065 deg.
  orientation_ik_elbow_mixed: { deg: 0.1, mm: 0 },
  // opensim-core's block hung from one RigidTendonMuscle, lifted to where the muscle holds its weight: 1.4e-5 mm.
  block_rigid_tendon: { deg: 0, mm: 3e-5 },
  // leg6dof9musc (an OpenSim 2.x document), only its ankle free, every muscle at 0.3: the foot turns down to
  // -77 deg. Its toes' principal moments 0, 0, 9.0e-4 kg m^2 had locked the foot in the engine (it stayed at
  // -0.9 deg, 76 off: engineInertia.ts): ankle 0.48 deg; with the toes and calcaneus folded into the talus's
  // engine body (multibodyWorld.ts), 2.3e-5 deg.
  leg6_ankle_cocontraction: { deg: 5e-5, mm: 0 },
  // The same leg, only its knee free, every muscle at 0.05: the knee past its clamped range (as OpenSim's forward
  // dynamics lets it) to 14 deg, where the ConditionalPathPoints read it where it is: worst 0.0041 deg (0.019 with the
  // welds apart, 3.3 while the paths saw it clamped to its range).
  leg6_knee_past_range: { deg: 0.006, mm: 0, unclamped: true },
  // opensim-core's one-leg Rajagopal 2015 (9 Millard muscles with rigid tendons), pelvis held, every muscle at
  // 0.05: worst hip flexion 0.098 deg (the ankle 1.18 deg off with the rigid tendons' damping explicit and the
  // calcaneus on its own engine body: muscleDamping.ts, multibodyWorld.ts).
  one_leg_all: { deg: 0.12, mm: 0 },
  // The soleus alone at 0.5, the foot down past its clamped range to -50 deg (OpenSim's forward dynamics does not
  // hold it; held, the engine stops the foot at -40 deg, 10 deg off): worst hip rotation 0.50 deg (1.19 with the
  // damping explicit and the welds apart, 109 with the damping implicit and the welds apart).
  one_leg_soleus: { deg: 0.6, mm: 0, unclamped: true },
  // opensim-core's moment-arm test leg, its knee's two translations coordinates of their own tied to its angle by
  // CoordinateCouplerConstraints (joined as the written-out knee: description.ts ownCouplersFolded), the patella a
  // follower; OpenSim at accuracy 1e-7 (at 1e-3 its swing lost 5.5 deg of amplitude in 1.1 s). The shank swinging
  // from 69 deg of flexion to 63 of extension and back (past the knee's clamped range, as OpenSim's forward dynamics
  // lets it): worst pat_angle_r 0.36 deg, knee 0.20, tib_tx_r 7.2e-3 mm; the vastus at 0.2: pat_angle_r 0.024 deg,
  // tib_ty_r 2.8e-4 mm.
  constrained_knee_swing: { deg: 0.4, mm: 0.01, unclamped: true },
  constrained_knee_vastus: { deg: 0.03, mm: 4e-4, unclamped: true },
  // opensim-core's wrist (wrist_mass.osim: MoBL-ARMS's carpal chain, every body 1 kg), forearm held: flexion's
  // couplers move the carpal rows, deviation's joint moves on its own below a follower, which the Rapier
  // construction cannot join, so it runs in its own coordinates (reducedSimulation.ts). Flexors with the fingers
  // held: worst deviation 0.0020 deg; the index finger free below the distal row: DIP 0.077 deg.
  wrist_flexors: { deg: 0.0024, mm: 0, unclamped: true },
  wrist_fingers: { deg: 0.093, mm: 0, unclamped: true },
  // Neck3dof: seven vertebrae on couplers of the head's three angles, the skull held to the ground by a
  // PointConstraint (on a follower: in its own coordinates too): worst yaw 0.129 deg.
  neck_point_constraint: { deg: 0.155, mm: 0, unclamped: true },
  // opensim-core's thoracoscapular shoulder, thorax and arm held: the scapula on its ScapulothoracicJoint (sliding
  // on the thorax's ellipsoid as it turns: no engine joint) held to the clavicle by the AC PointConstraint, turned
  // by the serratus and the middle trapezius (33 Millard muscles, one with a rigid tendon of slack length 0):
  // worst scapula_upward_rot 0.0032 deg.
  shoulder_scapula: { deg: 0.0038, mm: 0, unclamped: true },
};
const DEG = 180 / Math.PI;

/** Per unheld coordinate: our mean over the last 0.5 s minus OpenSim's, rad or m. */
async function lastHalfSecondErrors(
  c: Case,
  model: AnyModel = loadFixtureModel(c.model.replace(/\.osim$/, '')),
  limitClamped = true,
  reduced = false,
): Promise<{ name: string; error: number; translational: boolean }[]> {
  const unwrapped = new Set(c.unwrapped ?? []);
  const run: AnyModel =
    unwrapped.size === 0
      ? model
      : { ...model, muscles: model.muscles.map((m) => (unwrapped.has(m.name) ? { ...m, wraps: [] } : m)) };
  const options = { hold: c.locked, excitations: c.excitations, initialPose: c.initial, limitClamped };
  const sim = reduced ? new ReducedSimulation(run, options) : await createModelPlant(run, options);
  const held = new Set([...c.locked, ...model.coordinates.filter((x) => x.locked).map((x) => x.name)]);
  const every = Math.round(0.01 / sim.dt);
  const steps = Math.round(fixture.settings.duration_s / sim.dt);
  const from = Math.round((fixture.settings.duration_s - 0.5) / sim.dt);
  const sums = new Float64Array(sim.coordinateNames.length);
  let n = 0;
  const q = new Float64Array(sim.coordinateNames.length);
  for (let s = 1; s <= steps; s++) {
    sim.step(1);
    if (s >= from && s % every === 0) {
      sim.coordinates(q);
      for (let i = 0; i < q.length; i++) sums[i] = sums[i]! + q[i]!;
      n++;
    }
  }
  sim.free();
  return sim.coordinateNames
    .filter((name) => !held.has(name))
    .map((name) => ({
      name,
      error: sums[sim.coordinateNames.indexOf(name)]! / n - c.last_half_second_mean[name]!,
      translational: c.translational.includes(name),
    }));
}

describe('agreement with OpenSim forward dynamics, any model', () => {
  it('is OpenSim 4.6, with every case this file bounds', () => {
    expect(fixture.opensim_version.startsWith('4.6')).toBe(true);
    const names = fixture.cases.map((c) => c.name);
    for (const name of Object.keys(BOUNDS)) expect(names).toContain(name);
  });

  for (const [name, bound] of Object.entries(BOUNDS)) boundCase(name, bound, !bound.unclamped, false);
});

/** A case's test: every unheld coordinate's last 0.5 s mean within the bound (deg, or mm for translations). */
function boundCase(
  name: string,
  bound: { deg: number; mm: number },
  limitClamped: boolean,
  reduced: boolean,
): void {
  const within = [bound.deg > 0 ? `${bound.deg} deg` : '', bound.mm > 0 ? `${bound.mm} mm` : ''].filter(
    Boolean,
  );
  it(`${name}: last 0.5 s means within ${within.join(', ')}`, async () => {
    const c = fixture.cases.find((x) => x.name === name)!;
    const errors = await lastHalfSecondErrors(c, undefined, limitClamped, reduced);
    expect(errors.length).toBeGreaterThan(0);
    for (const e of errors) {
      if (e.translational) expect(Math.abs(e.error) * 1000, e.name).toBeLessThan(bound.mm);
      else expect(Math.abs(e.error) * DEG, e.name).toBeLessThan(bound.deg);
    }
  });
}

/**
 * Every case in the model's own coordinates (reducedSimulation.ts, which the models the Rapier construction joins
 * run too), OpenSim's ranges not held, as OpenSim's forward dynamics does not hold them: the worst coordinate
 * (deg; mm for translations), measured, with a little room. Closer to OpenSim than the Rapier construction on
 * most: gait2354's hamstrings 0.190 deg (1.40 in Rapier), subject_walk_scaled's 0.445 (1.41), the one-leg soleus
 * 0.126 (0.50), the constrained knee's swing 0.054 (0.36); not on leg6dof9musc's ankle, 0.0046 (2.3e-5), the squat
 * model's knee, 0.069 (0.024), or futureTaskSpace's elbow, 0.279 (0.156). The held forces' positions are
 * symplectic Euler's (reducedSimulation.ts): with Runge-Kutta's alone the squat's knee was 0.0017 deg off and the
 * neck 0.056, but a muscle's stiffness grew oscillations.
 */
const REDUCED_BOUNDS: Readonly<Record<string, { deg: number; mm: number }>> = {
  tug_of_war_muscle1: { deg: 0, mm: 5e-5 },
  tug_of_war_muscle2: { deg: 0, mm: 0.0007 },
  tug_of_war_millard: { deg: 0, mm: 1.8e-6 },
  gait2354_hamstrings: { deg: 0.23, mm: 0 },
  gait2354_iliopsoas_soleus: { deg: 0.073, mm: 0 },
  arm26_biceps: { deg: 0.14, mm: 0 },
  arm26_triceps: { deg: 0.066, mm: 0 },
  squat_hung_quadriceps: { deg: 0.083, mm: 0 },
  squat_hung_quadriceps_unwrapped: { deg: 0.083, mm: 0 },
  walk_seated_quadriceps: { deg: 0.018, mm: 0 },
  walk_quadriceps: { deg: 0.37, mm: 0 },
  walk_hamstrings_calf: { deg: 0.53, mm: 0 },
  task_space_elbow: { deg: 0.33, mm: 0 },
  task_space_shoulder: { deg: 0.2, mm: 0 },
  orientation_ik_elbow_mixed: { deg: 0.08, mm: 0 },
  block_rigid_tendon: { deg: 0, mm: 1e-11 },
  leg6_ankle_cocontraction: { deg: 0.0056, mm: 0 },
  one_leg_soleus: { deg: 0.15, mm: 0 },
  one_leg_all: { deg: 0.1, mm: 0 },
  leg6_knee_past_range: { deg: 0.0115, mm: 0 },
  constrained_knee_swing: { deg: 0.065, mm: 0.0066 },
  constrained_knee_vastus: { deg: 0.079, mm: 0.0011 },
  wrist_flexors: { deg: 0.0024, mm: 0 },
  wrist_fingers: { deg: 0.093, mm: 0 },
  neck_point_constraint: { deg: 0.155, mm: 0 },
  shoulder_scapula: { deg: 0.0038, mm: 0 },
};

describe('agreement with OpenSim forward dynamics, any model, in its own coordinates', () => {
  it('bounds every case of the fixture', () => {
    expect(Object.keys(REDUCED_BOUNDS).sort()).toEqual(fixture.cases.map((c) => c.name).sort());
  });

  for (const [name, bound] of Object.entries(REDUCED_BOUNDS)) boundCase(name, bound, false, true);
});

// The soleus alone at 0.5 on the one-leg model turns the foot down at about the muscle's largest shortening speed
// (OpenSim's ankle -0.19 rad at 20 ms): the first 20 ms, sampled every 0.01 s, within 0.020 rad of OpenSim's
// (1.33 with the damping explicit and the calcaneus welded apart, the ankle at -1.52 by 20 ms).
describe('a light segment pulled by a strong rigid-tendon muscle', () => {
  it('one_leg_soleus: the first 20 ms within 0.025 rad of OpenSim', async () => {
    const c = fixture.cases.find((x) => x.name === 'one_leg_soleus')!;
    const sim = await ModelSimulation.create(loadFixtureModel(c.model.replace(/\.osim$/, '')), {
      hold: c.locked,
      excitations: c.excitations,
      limitClamped: false,
    });
    const held = new Set([...c.locked, ...c.file_locked!]);
    const q = new Float64Array(sim.coordinateNames.length);
    let worst = 0;
    for (const row of c.rows!.slice(1, 3)) {
      sim.step(Math.round(row[0]! / sim.dt) - sim.steps);
      sim.coordinates(q);
      sim.coordinateNames.forEach((name, i) => {
        if (!held.has(name)) worst = Math.max(worst, Math.abs(q[i]! - row[c.columns.indexOf(name)]!));
      });
    }
    sim.free();
    expect(worst).toBeLessThan(0.025);
  });
});

// gait2392 itself body for body (its 12 bodies, not the ragdoll) against the ragdoll's OpenSim runs (pelvis,
// lumbar, subtalar, mtp locked): its Thelen file against forward.json, its Millard file (public/
// muscles-millard.json, each muscle a Millard2012EquilibriumMuscle) against forward_millard.json. In the Thelen
// seed experiment OpenSim's knee hyperextends to 21 deg, past its +10 deg range, where its MovingPathPoints stop
// at the range (point.ts); before the paths did so too, the model simulation's knee went to 42 deg there.
interface BodyForBody {
  settings: { duration_s: number; locked_coordinates: string[]; free_coordinates: string[] };
  patterns: {
    name: string;
    excitations: Record<string, number>;
    last_half_second_mean: Record<string, number>;
  }[];
}
const readFixture = (file: string): BodyForBody =>
  JSON.parse(readFileSync(fileURLToPath(new URL(`../fixtures/opensim/${file}`, import.meta.url)), 'utf8'));

const BODY_FOR_BODY: readonly {
  label: string;
  fixture: string;
  model: () => AnyModel;
  /** deg, per pattern: the measured worst with a little room. */
  bounds: Readonly<Record<string, number>>;
}[] = [
  {
    label: 'gait2392 body for body',
    fixture: 'forward.json',
    model: loadRepoModel,
    // Measured worst (deg): passive 0.20, hamstrings 1.87 and iliopsoas 1.65 (hip rotation R),
    // sartorius-gracilis 0.17, soleus 0.21, seed experiment 0.55 (hip rotation R).
    bounds: {
      passive: 0.3,
      hamstrings: 2.0,
      sartorius_gracilis: 0.3,
      iliopsoas: 1.8,
      soleus: 0.3,
      seed_experiment: 0.6,
    },
  },
  {
    label: 'gait2392 Millard body for body',
    fixture: 'forward_millard.json',
    model: loadRepoMillardModel,
    // Measured worst (deg; hip rotation R, L for iliopsoas and soleus): passive 0.207, hamstrings 0.216,
    // sartorius-gracilis 0.212, iliopsoas 0.182, soleus 0.222, seed experiment 0.206.
    bounds: {
      passive: 0.25,
      hamstrings: 0.25,
      sartorius_gracilis: 0.25,
      iliopsoas: 0.25,
      soleus: 0.25,
      seed_experiment: 0.25,
    },
  },
];

for (const { label, fixture: file, model, bounds } of BODY_FOR_BODY) {
  const runs = readFixture(file);
  describe(`agreement with OpenSim forward dynamics, ${label}`, () => {
    for (const [name, bound] of Object.entries(bounds)) {
      it(`${name}: last 0.5 s means of hips, knees and ankles within ${bound} deg`, async () => {
        const p = runs.patterns.find((x) => x.name === name)!;
        const errors = await lastHalfSecondErrors(
          {
            name,
            model: 'gait2392',
            locked: runs.settings.locked_coordinates,
            excitations: p.excitations,
            columns: [],
            translational: [],
            last_half_second_mean: p.last_half_second_mean,
          },
          model(),
        );
        const compared = errors.filter((e) => runs.settings.free_coordinates.includes(e.name));
        expect(compared.map((e) => e.name).sort()).toEqual([...runs.settings.free_coordinates].sort());
        for (const e of compared) expect(Math.abs(e.error) * DEG, e.name).toBeLessThan(bound);
      });
    }
  });
}
