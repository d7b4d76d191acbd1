// ElasticFoundationForce (mesh contact) simulated body for body against OpenSim 4.6's forward dynamics of the same
// files (tests/fixtures/opensim/elastic_foundation.json, scripts/reference/elastic_foundation.py; OpenSim's
// Runge-Kutta-Merson at accuracy 1e-9): opensim-core's bouncing ball (its sphere.obj mesh) dropped 0.1 m onto its
// floor, the tug of war's block (blockRemesh192.obj, muscles off) dropped 1 cm while sliding and turning on its
// floor, the block dropped onto a ContactSphere off its top, and a ball's sphere mesh dropped onto a sphere mesh on
// the ground (mesh on mesh), rolling off it; every coordinate every 0.01 s, and the contact force on the moving
// body at every sample where OpenSim's has been in contact since the one before (ours from our state there).
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { ElasticFoundationForces, elasticSets } from '../../src/model/force/elasticFoundation.ts';
import { WRENCH_STRIDE } from '../../src/model/kinematics/layout.ts';
import { contactMeshesOf } from '../../src/model/mesh/contactMesh.ts';
import { parseOsim } from '../../src/model/osim/parse.ts';
import type { AnyModel } from '../../src/model/schema.ts';
import { type ForwardRun, forwardErrors } from '../helpers/opensimForward.ts';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));
const fixture = JSON.parse(readFileSync(here('../fixtures/opensim/elastic_foundation.json'), 'utf8')) as {
  forward: Record<'ball' | 'block' | 'dome' | 'shells', ElasticRun>;
};

/** A forward run with the force's record at each sample. */
type ElasticRun = ForwardRun & { forces: Record<string, Record<string, number>>[] };
const contact = (file: string) => here(`../fixtures/opensim/contact/${file}`);

function read(file: string): { model: AnyModel; meshes: ReturnType<typeof contactMeshesOf> } {
  const model = parseOsim(readFileSync(contact(file), 'utf8'), file);
  return {
    model,
    meshes: contactMeshesOf(model, (f) => new Uint8Array(readFileSync(contact(f))), 'is missing'),
  };
}

/** OpenSim's force on `body` at sample k of the run (N, in ground). */
function recorded(run: ElasticRun, k: number, body: string): number[] {
  const record = run.forces[k]!;
  const name = Object.keys(record)[0]!;
  return ['X', 'Y', 'Z'].map((a) => record[name]![`${name}.${body}.force.${a}`]!);
}

/**
 * The model run from the run's start, stepped to each sample: every coordinate's worst error (rad, m) over the
 * run and over its last `tail` s; and the contact force on `body` from our state at each sample where OpenSim's
 * body has been in contact since the sample before (its force not zero at both) against OpenSim's there, its
 * worst and median error relative to OpenSim's force, and how many samples.
 */
async function simulate(
  file: string,
  run: ElasticRun,
  body: string,
  tail: number,
): Promise<{
  worst: number;
  at: string;
  late: number;
  force: { worst: number; median: number; samples: number };
}> {
  const { model, meshes } = read(file);
  let forces: ElasticFoundationForces | null = null;
  let b = -1;
  const errors: number[] = [];
  const options = { initialPose: run.initial, initialSpeeds: run.speeds, contactMeshes: meshes };
  const coordinates = await forwardErrors(model, run, options, tail, (sim, k) => {
    if (forces === null) {
      const names = new Map(sim.bodyNames.map((n, i) => [n, i]));
      forces = new ElasticFoundationForces(elasticSets(model, meshes, (n) => names.get(n)));
      b = names.get(body)!;
    }
    const want = recorded(run, k, body);
    const size = Math.hypot(...want);
    if (size === 0 || Math.hypot(...recorded(run, k - 1, body)) === 0) return;
    const w = new Float64Array(WRENCH_STRIDE * sim.bodyNames.length);
    forces.add(sim.bodyTransforms(), sim.bodyVelocities(), w);
    errors.push(Math.hypot(...want.map((x, i) => w[WRENCH_STRIDE * b + i]! - x)) / size);
  });
  errors.sort((x, y) => x - y);
  const force = { worst: errors.at(-1)!, median: errors[errors.length >> 1]!, samples: errors.length };
  return { ...coordinates, force };
}

describe('ElasticFoundationForce against OpenSim 4.6', () => {
  it("drops opensim-core's EF bouncing ball onto its floor as OpenSim does", async () => {
    const r = await simulate('BouncingBallModelEF.osim', fixture.forward.ball, 'ball', 0.5);
    // Measured: worst 9.6e-5 m (ball_ty at 0.16 s, its first bounce), 1.3e-5 m over the last 0.5 s as it settles
    // 3 cm deep; the force at 130 samples in contact within 1.1e-3 of OpenSim's (median), 0.18 at worst (in the
    // bounce, where a small lag moves a fast-changing force).
    expect(r.worst).toBeLessThan(1.5e-4);
    expect(r.late).toBeLessThan(2e-5);
    expect(r.force.samples).toBeGreaterThan(120);
    expect(r.force.median).toBeLessThan(2e-3);
    expect(r.force.worst).toBeLessThan(0.25);
  });

  it("slides the tug of war's block on its floor as OpenSim does", async () => {
    const r = await simulate('tug_of_war_block_EF.osim', fixture.forward.block, 'block', 0.5);
    // Measured: worst 1.1e-3 rad (its rocking about z at 0.91 s: the stiff, barely damped block bounces on its
    // edges all the way); the force at the 26 samples in contact within 1.4e-2 of OpenSim's (median), 0.18 at worst.
    expect(r.worst).toBeLessThan(1.5e-3);
    expect(r.force.samples).toBeGreaterThan(20);
    expect(r.force.median).toBeLessThan(2.5e-2);
    expect(r.force.worst).toBeLessThan(0.25);
  });

  it('drops the block onto a ContactSphere as OpenSim does', async () => {
    const r = await simulate('block_on_sphere_EF.osim', fixture.forward.dome, 'block', 0.5);
    // Measured: worst 4.4e-4 rad (block_rz at 0.42 s), 3.6e-4 over the last 0.5 s; the force at 95 samples in
    // contact within 1.5e-3 of OpenSim's (median), 0.042 at worst.
    expect(r.worst).toBeLessThan(6e-4);
    expect(r.late).toBeLessThan(5e-4);
    expect(r.force.samples).toBeGreaterThan(80);
    expect(r.force.median).toBeLessThan(2.5e-3);
    expect(r.force.worst).toBeLessThan(0.06);
  });

  it('drops a ball mesh onto a mesh dome, to roll off it, as OpenSim does', async () => {
    const r = await simulate('mesh_on_mesh_EF.osim', fixture.forward.shells, 'ball', 0.5);
    // Measured: worst 5.2e-4 rad (ball_ry at 1 s, rolled off and falling); the force at the 24 samples it rolls on
    // the dome within 1.7e-2 of OpenSim's (median), 0.13 at worst.
    expect(r.worst).toBeLessThan(7e-4);
    expect(r.force.samples).toBeGreaterThan(20);
    expect(r.force.median).toBeLessThan(2.5e-2);
    expect(r.force.worst).toBeLessThan(0.2);
  });
});
