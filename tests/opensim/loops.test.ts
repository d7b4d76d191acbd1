// A four-bar linkage (three pinned links, a PointConstraint holding the third's end on the ground) falling under
// gravity from its assembled pose, simulated body for body (the constraint an extra Rapier spherical joint closing
// the loop), against OpenSim 4.6's forward dynamics of the same file (tests/fixtures/opensim/loops.json,
// loops/four_bar.osim; scripts/reference/loops.py, integrator accuracy 1e-8); and the other body constraints the
// same way (point_on_line.json, distance.json: scripts/reference/point_on_line.py, distance.py).
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { solveTree } from '../../src/model/kinematics/forward.ts';
import { compileLoops, loopErrors, loopRows } from '../../src/model/multibody/loops.ts';
import { parseOsim } from '../../src/model/osim/parse.ts';
import { geometryReport } from '../../src/model/path/report.ts';
import { ModelSimulation } from '../../src/sim/modelSimulation.ts';
import { ReducedSimulation } from '../../src/sim/reducedSimulation.ts';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));
interface GeometryPose {
  coordinates: Record<string, number>;
  muscles: Record<string, { length: number; moment_arms: Record<string, number> }>;
}
const fixture = JSON.parse(readFileSync(here('../fixtures/opensim/loops.json'), 'utf8')) as {
  four_bar: { forward: { columns: string[]; rows: number[][] } };
  five_bar: { geometry: GeometryPose[] };
};
const DEG = 180 / Math.PI;

describe('a four-bar linkage closed by a PointConstraint against OpenSim 4.6', () => {
  it('swings as OpenSim swings it, the loop held shut', async () => {
    const model = parseOsim(
      readFileSync(here('../fixtures/opensim/loops/four_bar.osim'), 'utf8'),
      'four_bar.osim',
    );
    const sim = await ModelSimulation.create(model);
    const tree = sim.description.tree;
    const { columns, rows } = fixture.four_bar.forward;
    const index = columns.slice(1, 4).map((c) => tree.coordinateIndex.get(c)!);
    const loops = compileLoops(tree, model.bodyConstraints!);
    const e = new Float64Array(3);
    const steps = Math.round(0.01 / sim.dt);
    let worst = 0;
    let late = 0;
    let gap = 0;
    let range = 0;
    for (const row of rows.slice(1)) {
      sim.step(steps);
      const q = sim.coordinates();
      index.forEach((c, k) => {
        const d = Math.abs(q[c]! - row[k + 1]!);
        worst = Math.max(worst, d);
        if (row[0]! > 1.5 - 1e-9) late = Math.max(late, d);
        range = Math.max(range, Math.abs(row[k + 1]! - rows[0]![k + 1]!));
      });
      loopErrors(solveTree(tree, q).bodies, loops, e);
      gap = Math.max(gap, Math.hypot(e[0]!, e[1]!, e[2]!));
    }
    sim.free();
    // OpenSim's crank swings through 2.5 rad and back twice.
    expect(range).toBeGreaterThan(2.4);
    // Measured: 3.39 deg at worst (in the last 0.5 s, the phase of the second swing: 0.82 at a 0.5 ms step), the
    // loop open by at most 5.8e-6 m (Rapier's f32 positions and its impulse joints' drift; OpenSim's 7e-10).
    expect(worst * DEG).toBeLessThan(3.5);
    expect(late * DEG).toBeLessThan(3.5);
    expect(gap).toBeLessThan(7e-6);
  });
});

describe('moment arms on a five-bar linkage against OpenSim 4.6', () => {
  it("are computeMomentArm's: the unit speed projected onto the PointConstraint", () => {
    const model = parseOsim(
      readFileSync(here('../fixtures/opensim/loops/five_bar.osim'), 'utf8'),
      'five_bar.osim',
    );
    const worst = (m: typeof model) => {
      let length = 0;
      let arm = 0;
      let count = 0;
      for (const pose of fixture.five_bar.geometry) {
        const ours = geometryReport(m, [pose.coordinates])[0]!.muscles;
        for (const [name, ref] of Object.entries(pose.muscles)) {
          length = Math.max(length, Math.abs(ours[name]!.length - ref.length));
          for (const [c, want] of Object.entries(ref.moment_arms)) {
            count++;
            arm = Math.max(arm, Math.abs((ours[name]!.moment_arms[c] ?? 0) - want));
          }
        }
      }
      return { length, arm, count };
    };
    // Measured: 2.2e-16 m and 3.3e-14 m at 6 poses, 3 muscles, 4 coordinates (two degrees of freedom, so the
    // projection's unit weights matter); without the projection the moment arms are up to 1.13 m off.
    const got = worst(model);
    expect(got.count).toBe(72);
    expect(got.length).toBeLessThan(1e-15);
    expect(got.arm).toBeLessThan(1e-13);
    expect(worst({ ...model, bodyConstraints: [] }).arm).toBeGreaterThan(1);
  });
});

describe('a bead held on a tilted line by a PointOnLineConstraint against OpenSim 4.6', () => {
  it('slides and tumbles as OpenSim moves it, the point kept on the line', async () => {
    // tests/fixtures/opensim/point_on_line.json, loops/bead_on_line.osim (scripts/reference/point_on_line.py).
    const reference = JSON.parse(readFileSync(here('../fixtures/opensim/point_on_line.json'), 'utf8')) as {
      forward: { columns: string[]; rows: number[][]; off_line_m: number };
    };
    const model = parseOsim(
      readFileSync(here('../fixtures/opensim/loops/bead_on_line.osim'), 'utf8'),
      'bead_on_line.osim',
    );
    const sim = await ModelSimulation.create(model);
    const tree = sim.description.tree;
    const { columns, rows } = reference.forward;
    const index = columns.slice(1).map((c) => tree.coordinateIndex.get(c)!);
    const loops = compileLoops(tree, model.bodyConstraints!);
    const e = new Float64Array(2);
    const steps = Math.round(0.01 / sim.dt);
    let rotation = 0;
    let translation = 0;
    let slid = 0;
    let off = 0;
    const first = sim.coordinates();
    // The assembled pose: OpenSim's to Rapier's f32.
    let assembled = 0;
    index.forEach((c, k) => {
      assembled = Math.max(assembled, Math.abs(first[c]! - rows[0]![k + 1]!));
    });
    for (const row of rows.slice(1)) {
      sim.step(steps);
      const q = sim.coordinates();
      index.forEach((c, k) => {
        const d = Math.abs(q[c]! - row[k + 1]!);
        if (k < 3) rotation = Math.max(rotation, d);
        else translation = Math.max(translation, d);
        if (k >= 3) slid = Math.max(slid, Math.abs(row[k + 1]! - rows[0]![k + 1]!));
      });
      loopErrors(solveTree(tree, q).bodies, loops, e);
      off = Math.max(off, Math.hypot(e[0]!, e[1]!));
    }
    sim.free();
    // The bead slides 2.03 m along the line in the second.
    expect(slid).toBeGreaterThan(2);
    // Measured: assembled within 1.7e-9 (rad, m) of OpenSim's, then at most 0.21 deg and 1.0 mm from it, the
    // point off the line by at most 4.5e-7 m (Rapier's f32 positions and its impulse joint's drift; OpenSim's
    // 5.3e-10).
    expect(assembled).toBeLessThan(3e-9);
    expect(rotation * DEG).toBeLessThan(0.25);
    expect(translation).toBeLessThan(1.2e-3);
    expect(off).toBeLessThan(6e-7);
    expect(reference.forward.off_line_m).toBeLessThan(1e-9);
  });
});

const distance = JSON.parse(readFileSync(here('../fixtures/opensim/distance.json'), 'utf8')) as {
  rod_four_bar: {
    assembled: Record<string, number>;
    geometry: GeometryPose[];
    forward: { columns: string[]; rows: number[][]; rod_error_m: number };
  };
  knee_patella_ligament: {
    assembled: Record<string, number>;
    forward: { columns: string[]; rows: number[][]; rod_error_m: number };
  };
};

/** A model's fall against OpenSim's every 0.01 s: the worst coordinate distance, its range, the worst rod error. */
async function fall(file: string, reference: { columns: string[]; rows: number[][] }) {
  // Without muscles, as the fixture's falls are.
  const model = {
    ...parseOsim(readFileSync(here(`../fixtures/opensim/loops/${file}`), 'utf8'), file),
    muscles: [],
  };
  const sim = await ModelSimulation.create(model, { limitClamped: false });
  const tree = sim.description.tree;
  const { columns, rows } = reference;
  const index = columns.slice(1).map((c) => tree.coordinateIndex.get(c)!);
  const loops = compileLoops(tree, model.bodyConstraints!);
  const e = new Float64Array(1);
  const steps = Math.round(0.01 / sim.dt);
  const first = sim.coordinates();
  let assembled = 0;
  index.forEach((c, k) => {
    assembled = Math.max(assembled, Math.abs(first[c]! - rows[0]![k + 1]!));
  });
  let worst = 0;
  let range = 0;
  let rod = 0;
  for (const row of rows.slice(1)) {
    sim.step(steps);
    const q = sim.coordinates();
    index.forEach((c, k) => {
      worst = Math.max(worst, Math.abs(q[c]! - row[k + 1]!));
      range = Math.max(range, Math.abs(row[k + 1]! - rows[0]![k + 1]!));
    });
    loopErrors(solveTree(tree, q).bodies, loops, e);
    rod = Math.max(rod, Math.abs(e[0]!));
  }
  sim.free();
  return { assembled, worst, range, rod };
}

describe('a ConstantDistanceConstraint (a rod between two points) against OpenSim 4.6', () => {
  it('holds a four-bar shut by a massless rod as OpenSim swings it, pulling and pushing', async () => {
    const got = await fall('rod_four_bar.osim', distance.rod_four_bar.forward);
    // OpenSim's crank swings from 0.8 rad through 4.29 rad and back, the rod held within 1e-9 m.
    expect(got.range).toBeGreaterThan(4.2);
    expect(distance.rod_four_bar.forward.rod_error_m).toBeLessThan(2e-9);
    // Measured: assembled within 1.2e-8 rad of OpenSim's, then within 0.049 rad over the 2 s, the rod's length
    // within 1.1e-5 m (the engine frames aimed along the rod where each step ends: description.ts distanceFrames).
    expect(got.assembled).toBeLessThan(2e-8);
    expect(got.worst).toBeLessThan(0.055);
    expect(got.rod).toBeLessThan(1.3e-5);
  });

  it("swings opensim-core's knee_patella_ligament (a 3.0 file: the patella held to the tibia by its ligament)", async () => {
    const got = await fall('knee_patella_ligament.osim', distance.knee_patella_ligament.forward);
    // The knee swings 0.06 rad; measured: assembled within 1.7e-8 rad of OpenSim's, then within 5.1e-5 rad over
    // 1 s, the ligament's length within 1.6e-7 m.
    expect(got.range).toBeGreaterThan(0.06);
    expect(got.assembled).toBeLessThan(2e-8);
    expect(got.worst).toBeLessThan(6e-5);
    expect(got.rod).toBeLessThan(2e-7);
  });

  it("takes computeMomentArm's moment arms about the rod's coupled coordinates", () => {
    const model = parseOsim(
      readFileSync(here('../fixtures/opensim/loops/rod_four_bar.osim'), 'utf8'),
      'rod_four_bar.osim',
    );
    let length = 0;
    let arm = 0;
    let count = 0;
    let unprojected = 0;
    for (const pose of distance.rod_four_bar.geometry) {
      const ours = geometryReport(model, [pose.coordinates])[0]!.muscles;
      const free = geometryReport({ ...model, bodyConstraints: [] }, [pose.coordinates])[0]!.muscles;
      for (const [name, ref] of Object.entries(pose.muscles)) {
        length = Math.max(length, Math.abs(ours[name]!.length - ref.length));
        for (const [c, want] of Object.entries(ref.moment_arms)) {
          count++;
          arm = Math.max(arm, Math.abs((ours[name]!.moment_arms[c] ?? 0) - want));
          unprojected = Math.max(unprojected, Math.abs((free[name]!.moment_arms[c] ?? 0) - want));
        }
      }
    }
    // Measured: lengths exact and moment arms within 2.2e-16 m at 6 poses, 2 muscles, 2 coordinates; without
    // the projection onto the rod up to 0.18 m off.
    expect(count).toBe(24);
    expect(length).toBeLessThan(1e-15);
    expect(arm).toBeLessThan(1e-15);
    expect(unprojected).toBeGreaterThan(0.1);
  });
});

describe("the same body constraints in the model's own coordinates (reducedSimulation.ts)", () => {
  /** The model's motion against OpenSim's every 0.01 s: the worst coordinate, the assembly's, the worst loop error. */
  function reducedFall(file: string, reference: { columns: string[]; rows: number[][] }, muscles: boolean) {
    const parsed = parseOsim(readFileSync(here(`../fixtures/opensim/loops/${file}`), 'utf8'), file);
    const model = muscles ? parsed : { ...parsed, muscles: [] };
    const sim = new ReducedSimulation(model, { limitClamped: false });
    const tree = sim.tree;
    const index = reference.columns.flatMap((c) => {
      const i = tree.coordinateIndex.get(c);
      return i === undefined ? [] : [i];
    });
    const loops = compileLoops(tree, model.bodyConstraints!);
    const e = new Float64Array(loopRows(loops));
    const steps = Math.round(0.01 / sim.dt);
    const first = sim.coordinates();
    let assembled = 0;
    index.forEach((c, k) => {
      assembled = Math.max(assembled, Math.abs(first[c]! - reference.rows[0]![k + 1]!));
    });
    let worst = 0;
    let gap = 0;
    for (const row of reference.rows.slice(1)) {
      sim.step(steps);
      const q = sim.coordinates();
      index.forEach((c, k) => {
        worst = Math.max(worst, Math.abs(q[c]! - row[k + 1]!));
      });
      loopErrors(solveTree(tree, q).bodies, loops, e);
      for (const x of e) gap = Math.max(gap, Math.abs(x));
    }
    return { assembled, worst, gap };
  }

  // Measured against OpenSim 4.6 (rad or m, the worst coordinate every 0.01 s; the loop's worst error): the four-bar
  // 3.5e-6 (3.39 deg in the Rapier construction), open by 1.1e-8 m; the bead on its line 7.5e-9, off it by
  // 1.5e-9 m; the rod four-bar 1.7e-6, the rod 2.7e-8 m off its length; the knee's patellar ligament 2.3e-8,
  // 8.6e-13 m. The constraints hold by Baumgarte's stabilization (treeDynamics.ts), not by projection.
  it('swings the four-bar as OpenSim swings it', () => {
    const got = reducedFall('four_bar.osim', fixture.four_bar.forward, true);
    expect(got.assembled).toBeLessThan(4e-7);
    expect(got.worst).toBeLessThan(4.2e-6);
    expect(got.gap).toBeLessThan(1.3e-8);
  });

  it('slides the bead on its line as OpenSim slides it', () => {
    const reference = JSON.parse(readFileSync(here('../fixtures/opensim/point_on_line.json'), 'utf8')) as {
      forward: { columns: string[]; rows: number[][] };
    };
    const got = reducedFall('bead_on_line.osim', reference.forward, true);
    expect(got.assembled).toBeLessThan(1e-10);
    expect(got.worst).toBeLessThan(9e-9);
    expect(got.gap).toBeLessThan(1.8e-9);
  });

  it('holds the rod four-bar and the patellar ligament as OpenSim does', () => {
    const rod = reducedFall('rod_four_bar.osim', distance.rod_four_bar.forward, false);
    expect(rod.worst).toBeLessThan(2.1e-6);
    expect(rod.gap).toBeLessThan(3.3e-8);
    const knee = reducedFall('knee_patella_ligament.osim', distance.knee_patella_ligament.forward, false);
    expect(knee.worst).toBeLessThan(2.8e-8);
    expect(knee.gap).toBeLessThan(1e-12);
  });
});
