// A model's ground contact: each moving body's inertia-equivalent box (placeholder inertias shrunk to water's
// density), contact groups by the root's subtrees, and gait2354 with its pelvis free dropped 3 cm: it lands, comes
// to rest on the ground without sinking into it, and two runs give the same doubles.
import { describe, expect, it } from 'vitest';
import { describeMultibody } from '../../src/model/multibody/description.ts';
import { principal } from '../../src/model/ragdoll/massProps.ts';
import { addModelGround, contactBoxes, contactGroups, weldHost } from '../../src/sim/modelGround.ts';
import { ModelSimulation } from '../../src/sim/modelSimulation.ts';
import { buildMultibodyWorld } from '../../src/sim/multibodyWorld.ts';
import { loadRapier } from '../../src/sim/rapier.ts';
import { loadFixtureModel } from '../helpers/model.ts';

const gait2354 = loadFixtureModel('gait2354_simbody');

describe('contact boxes', () => {
  it("are each moving body's inertia-equivalent box, a placeholder inertia's shrunk to water's density", () => {
    const d = describeMultibody(gait2354);
    const boxes = contactBoxes(d);
    expect(boxes.map((b) => d.bodies[b.body]!.name)).toEqual(d.bodies.map((b) => b.name));
    for (const box of boxes) {
      const body = d.bodies[box.body]!;
      const { x, y, z } = box.halfExtents;
      const density = body.mass.mass / (8 * x * y * z);
      const p = principal(body.mass.inertia).moments;
      const m = body.mass.mass / 3;
      if (body.name.startsWith('talus')) {
        // gait2354's talus: 0.1 kg with 0.001 kg m^2 about each axis; its box shrunk from 12.2 cm to 2.3 cm.
        expect(density).toBeCloseTo(1000, 9);
        expect(x).toBeCloseTo(0.0232, 4);
      } else if (density > 1000 * (1 + 1e-9) && Math.min(x, y, z) > 0.005) {
        // The box's own moments are the body's (not where a half-extent is held at its 5 mm least: the toes).
        expect(m * (y * y + z * z)).toBeCloseTo(p.x, 12);
        expect(m * (x * x + z * z)).toBeCloseTo(p.y, 12);
        expect(m * (x * x + y * y)).toBeCloseTo(p.z, 12);
      }
    }
  });

  it("leave out a coupler's followers (subject_walk_scaled's patellae): kinematic bodies push as if infinitely heavy", () => {
    const d = describeMultibody(loadFixtureModel('subject_walk_scaled'));
    const named = contactBoxes(d).map((b) => d.bodies[b.body]!.name);
    const followers = d.bodies.filter((b) => b.follows >= 0).map((b) => b.name);
    expect(followers.sort()).toEqual(['patella_l', 'patella_r']);
    expect(named.filter((n) => followers.includes(n))).toEqual([]);
    expect(named).toContain('tibia_r');
  });

  it('group the bodies by the subtrees of the root: a leg does not touch itself, the root only the ground', () => {
    const d = describeMultibody(gait2354);
    const group = contactGroups(d);
    const of = (name: string) => group[d.bodies.findIndex((b) => b.name === name)]!;
    const touches = (a: string, b: string) =>
      ((of(a) >>> 16) & of(b)) !== 0 && ((of(b) >>> 16) & of(a)) !== 0;
    const leg = ['femur_r', 'tibia_r', 'talus_r', 'calcn_r', 'toes_r'];
    for (const a of leg) for (const b of leg) expect(touches(a, b)).toBe(false);
    expect(touches('calcn_r', 'calcn_l')).toBe(true);
    expect(touches('femur_l', 'torso')).toBe(true);
    expect(touches('pelvis', 'femur_r')).toBe(false);
    expect(touches('pelvis', 'torso')).toBe(false);
    // Every body touches the ground (bit 0).
    for (const g of group) expect(g & 1).toBe(1);
  });
});

describe("a welded body's box", () => {
  it("is a collider of its weld host (leg6dof9musc's toes and calcaneus on the talus), where the body's own would be", async () => {
    const R = await loadRapier();
    const d = describeMultibody(loadFixtureModel('leg6dof9musc'));
    const toes = d.bodies.findIndex((b) => b.name === 'toes_r');
    const calcn = d.bodies.findIndex((b) => b.name === 'calcn_r');
    const talus = d.bodies.findIndex((b) => b.name === 'talus_r');
    // mtp_r is a WeldJoint, subtalar_r's coordinate locked.
    expect(weldHost(d)(toes)).toBe(talus);
    expect(weldHost(d)(calcn)).toBe(talus);
    const rw = buildMultibodyWorld(R, d, [0, -9.80665, 0], {
      dt: 0.002,
      solverIterations: 4,
      pgsIterations: 1,
    });
    const ground = addModelGround(R, rw, d, [0, -9.80665, 0]);
    expect(rw.bodies[toes]!.numColliders()).toBe(0);
    expect(rw.bodies[calcn]!.numColliders()).toBe(0);
    expect(rw.bodies[talus]!.numColliders()).toBe(3);
    // The toes' box centre in ground, from the collider on the talus and from the toes' own pose.
    const box = ground.boxes.find((b) => b.body === toes)!;
    const collider = [0, 1, 2]
      .map((k) => rw.bodies[talus]!.collider(k))
      .find((c) => {
        const h = c.halfExtents()!;
        return Math.abs(h.x - box.halfExtents.x) < 1e-7 && Math.abs(h.z - box.halfExtents.z) < 1e-7;
      })!;
    const at = collider.translation();
    const pose = d.bodies[toes]!.pose;
    const c = box.center;
    const r = pose.rotation;
    const own = [0, 1, 2].map(
      (i) =>
        pose.translation[(['x', 'y', 'z'] as const)[i]!] +
        r[3 * i]! * c.x +
        r[3 * i + 1]! * c.y +
        r[3 * i + 2]! * c.z,
    );
    // Rapier keeps poses in single precision.
    expect(Math.hypot(at.x - own[0]!, at.y - own[1]!, at.z - own[2]!)).toBeLessThan(1e-6);
    rw.free();
  });
});

describe('gait2354 on the ground, pelvis free', () => {
  it('dropped 3 cm, lands and rests on the ground without sinking; two runs give the same doubles', async () => {
    const run = async () => {
      const sim = await ModelSimulation.create(gait2354, { ground: { clearance: 0.03 } });
      const ground = sim.ground!.height;
      // Rapier keeps poses in single precision.
      expect(sim.lowestContactPoint() - ground).toBeCloseTo(0.03, 6);
      let deepest = 0;
      const ty = sim.coordinateNames.indexOf('pelvis_ty');
      const q = new Float64Array(sim.coordinateNames.length);
      const late: number[] = [];
      for (let s = 1; s <= 1000; s++) {
        sim.step(1);
        deepest = Math.min(deepest, sim.lowestContactPoint() - ground);
        if (s >= 900) late.push(sim.coordinates(q)[ty]!);
        expect(q.every(Number.isFinite)).toBe(true);
      }
      const rest = sim.lowestContactPoint() - ground;
      const poses = sim.bodyTransforms();
      const start = gait2354.coordinates.find((c) => c.name === 'pelvis_ty')!.defaultValue;
      sim.free();
      return { deepest, rest, late, poses, start };
    };
    const [a, b] = [await run(), await run()];
    // It fell: the pelvis came down (the body collapses, its muscles off).
    expect(a.late.at(-1)!).toBeLessThan(a.start - 0.4);
    // Measured: 3.3 mm into the ground at worst, 2.2 mm at rest (lying on the ground).
    expect(a.deepest).toBeGreaterThan(-0.004);
    expect(Math.abs(a.rest)).toBeLessThan(0.0025);
    // At rest over the last 0.2 s.
    expect(Math.max(...a.late) - Math.min(...a.late)).toBeLessThan(1e-3);
    expect([...b.poses]).toEqual([...a.poses]);
  });
});
