import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { modelInfo, readModelText } from '../../../src/host/modelMode.ts';
import {
  ellipsoidDivisions,
  ellipsoidMesh,
  inertiaSemiAxes,
  modelBodies,
} from '../../../src/ui/scene/modelBodies.ts';

const fixture = (p: string) => new URL(`../../../e2e/fixtures/arm26/${p}`, import.meta.url);
const ARM26 = readFileSync(fixture('arm26.osim'), 'utf8');

describe('inertia ellipsoid', () => {
  it('has the semi-axes whose solid ellipsoid has the body mass and moments', () => {
    // A solid ellipsoid of semi-axes 0.1, 0.2, 0.3 m and 30 kg (a body segment's 1000 kg/m^3 or so): Ixx =
    // m (b^2 + c^2) / 5, ...
    const m = 30;
    const [a, b, c] = [0.1, 0.2, 0.3];
    const axes = inertiaSemiAxes(m, [
      (m * (b * b + c * c)) / 5,
      (m * (a * a + c * c)) / 5,
      (m * (a * a + b * b)) / 5,
      0,
      0,
      0,
    ]);
    expect(axes![0]).toBeCloseTo(a, 14);
    expect(axes![1]).toBeCloseTo(b, 14);
    expect(axes![2]).toBeCloseTo(c, 14);
    expect(inertiaSemiAxes(0, [0, 0, 0, 0, 0, 0])).toBeNull();
  });

  it('shrinks an ellipsoid lighter than 100 kg/m^3 to that density, its shape kept (made-up inertias)', () => {
    // The dynamic walker tutorial's foot: 0.2 g with moments of 2, 2 and 0.0002 kg m^2 (a 223 m semi-axis as a
    // solid); drawn at 100 kg/m^3, its long axis 0.21 m and the others at the 5 mm floor.
    const foot = inertiaSemiAxes(0.0002, [2, 2, 0.0002, 0, 0, 0])!;
    expect(foot[2]).toBeCloseTo(0.2122, 4);
    expect(foot[0]).toBe(0.005);
    expect(foot[1]).toBe(0.005);
    // Its thigh (1 kg; 2, 2, 0.02): 100 kg/m^3 exactly, the axes in their ratio 0.224 : 0.224 : 3.15.
    const thigh = inertiaSemiAxes(1, [2, 2, 0.02, 0, 0, 0])!;
    expect(((4 * Math.PI) / 3) * thigh[0] * thigh[1] * thigh[2] * 100).toBeCloseTo(1, 12);
    expect(thigh[2] / thigh[0]).toBeCloseTo(Math.sqrt(3.98 / 0.02), 10);
  });

  it('draws a point mass as a ball of water, and a disc of no thickness with that thickness (denser than 10 000 kg/m^3)', () => {
    // OpenSim's pendulum tutorials' rods: 1 kg, inertia 0 (a point): a ball of 1 kg at 1000 kg/m^3, 6.2 cm.
    const r = Math.cbrt(3 / (4 * Math.PI * 1000));
    expect(inertiaSemiAxes(1, [0, 0, 0, 0, 0, 0])).toEqual([r, r, r]);
    // leg6dof9musc's toes: 0.186 kg, moments 0, 0, 9.0e-4: semi-axes 0.11, 0.11 and the ball's 3.5 cm.
    const toes = inertiaSemiAxes(0.18614228, [0, 0, 0.00090462, 0, 0, 0])!;
    expect(toes[0]).toBeCloseTo(Math.sqrt((5 * 0.00090462) / (2 * 0.18614228)), 12);
    expect(toes[2]).toBeCloseTo(Math.cbrt((3 * 0.18614228) / (4 * Math.PI * 1000)), 12);
    // A ball of 5 cm at 5000 kg/m^3 (denser than tissue, lighter than the cap) keeps its axes.
    const m = 5000 * ((4 * Math.PI) / 3) * 0.05 ** 3;
    const I = (m * 2 * 0.05 ** 2) / 5;
    for (const a of inertiaSemiAxes(m, [I, I, I, 0, 0, 0])!) expect(a).toBeCloseTo(0.05, 12);
  });

  it('is a closed surface wound outward around its centre', () => {
    const centre = [0.5, -1, 2];
    const e = ellipsoidMesh(centre, [0.1, 0.2, 0.3]);
    const p = e.positions;
    for (let t = 0; t < e.triangles.length; t += 3) {
      const [i, j, k] = [3 * e.triangles[t]!, 3 * e.triangles[t + 1]!, 3 * e.triangles[t + 2]!];
      const u = [p[j]! - p[i]!, p[j + 1]! - p[i + 1]!, p[j + 2]! - p[i + 2]!];
      const v = [p[k]! - p[i]!, p[k + 1]! - p[i + 1]!, p[k + 2]! - p[i + 2]!];
      const n = [u[1]! * v[2]! - u[2]! * v[1]!, u[2]! * v[0]! - u[0]! * v[2]!, u[0]! * v[1]! - u[1]! * v[0]!];
      const out = [0, 1, 2].map((a) => (p[i + a]! + p[j + a]! + p[k + a]!) / 3 - centre[a]!);
      expect(n[0]! * out[0]! + n[1]! * out[1]! + n[2]! * out[2]!).toBeGreaterThan(0);
    }
    // Every edge is shared by exactly two triangles: no hole.
    const edges = new Map<string, number>();
    for (let t = 0; t < e.triangles.length; t += 3) {
      for (let s = 0; s < 3; s++) {
        const a = e.triangles[t + s]!;
        const b = e.triangles[t + ((s + 1) % 3)]!;
        const key = a < b ? `${a}-${b}` : `${b}-${a}`;
        edges.set(key, (edges.get(key) ?? 0) + 1);
      }
    }
    expect([...new Set(edges.values())]).toEqual([2]);
  });
});

describe('inertia ellipsoid tessellation', () => {
  /** How far inside the sphere of radius r about the origin each ring and meridian edge's middle lies (m). */
  function edgeDepths(r: number): number[] {
    const e = ellipsoidMesh([0, 0, 0], [r, r, r]);
    const p = e.positions;
    const depths: number[] = [];
    for (let t = 0; t < e.triangles.length; t += 3) {
      for (let s = 0; s < 3; s++) {
        const a = 3 * e.triangles[t + s]!;
        const b = 3 * e.triangles[t + ((s + 1) % 3)]!;
        // Ring edges (one height) and meridian edges (one longitude, or from a pole); the quads' diagonals
        // are left out.
        const ring = Math.abs(p[a + 1]! - p[b + 1]!) < 1e-12;
        const pole = (k: number) => Math.abs(Math.abs(p[k + 1]!) - r) < 1e-12;
        const meridian =
          pole(a) || pole(b) || Math.abs(Math.atan2(p[a + 2]!, p[a]!) - Math.atan2(p[b + 2]!, p[b]!)) < 1e-9;
        if (!ring && !meridian) continue;
        depths.push(
          r - Math.hypot((p[a]! + p[b]!) / 2, (p[a + 1]! + p[b + 1]!) / 2, (p[a + 2]! + p[b + 2]!) / 2),
        );
      }
    }
    return depths;
  }

  it('cuts each ellipsoid as finely as its size needs: ring and meridian edges within 5 mm of it, no finer', () => {
    // 10 cm: 10 segments (a 9-gon's edges would lie 6.0 mm in, a 10-gon's 4.9), 5 rings (a 10-gon meridian).
    expect(ellipsoidDivisions([0.1, 0.1, 0.1])).toEqual({ segments: 10, rings: 5 });
    const depths = edgeDepths(0.1);
    expect(Math.max(...depths)).toBeLessThan(0.005);
    expect(Math.max(...depths)).toBeGreaterThan(0.0045);
    // Clamped: a patella is still an ellipsoid, a large body no finer than 16 x 12.
    expect(ellipsoidDivisions([0.01, 0.005, 0.005])).toEqual({ segments: 6, rings: 4 });
    expect(ellipsoidDivisions([2, 2, 2])).toEqual({ segments: 16, rings: 12 });
    // The segments follow the larger equatorial semi-axis, the rings the largest of all.
    expect(ellipsoidDivisions([0.05, 0.3, 0.1])).toEqual(ellipsoidDivisions([0.1, 0.3, 0.02]));
  });
});

describe('modelBodies', () => {
  it('draws the supplied meshes on their bodies and an ellipsoid on a body with mass and no mesh', async () => {
    const info = modelInfo(readModelText(ARM26, 'arm26.osim'), 'arm26.osim', null, []);
    const files = new Map<string, () => Promise<Uint8Array | null>>([
      ['arm_r_humerus.vtp', async () => new Uint8Array(readFileSync(fixture('Geometry/arm_r_humerus.vtp')))],
      ['arm_r_ulna.vtp', async () => new TextEncoder().encode('not a vtp')],
      // A URL that answered 404: not supplied, not a failure.
      ['arm_r_radius.vtp', async () => null],
    ]);
    const r = await modelBodies(ARM26, info, files);
    expect(r.drawn).toEqual(['arm_r_humerus.vtp']);
    expect(r.failed).toHaveLength(1);
    expect(r.failed[0]).toMatch(/arm_r_ulna\.vtp/);
    expect(r.missing).toContain('arm_r_radius.vtp');
    expect(r.missing).toHaveLength(34);
    const bodies = r.asset.meshes.map((m) => [m.body, m.name]);
    expect(bodies).toEqual([
      ['r_humerus', 'arm_r_humerus.vtp'],
      ['base', 'base massless, not drawn'],
      ['r_ulna_radius_hand', 'r_ulna_radius_hand inertia ellipsoid'],
    ]);
    expect(info.contactShapes).toEqual([]);
  });

  it("draws a model's ContactSpheres and ContactMeshes on their bodies, half-spaces left to the floor", async () => {
    const contact = (p: string) => new URL(`../../fixtures/opensim/contact/${p}`, import.meta.url);
    // opensim-core's bouncing balls: a ContactSphere of 0.5 m (HuntCrossley), sphere.obj's mesh (EF), on the ball.
    const sphereOsim = readFileSync(contact('BouncingBall_HuntCrossley.osim'), 'utf8');
    const spheres = modelInfo(readModelText(sphereOsim, 'b.osim'), 'b.osim', null, []);
    expect(spheres.contactShapes.map((g) => [g.kind, g.body])).toEqual([['sphere', 'ball']]);
    const r = await modelBodies(sphereOsim, spheres, new Map());
    const ball = r.asset.meshes.find((m) => m.name.endsWith('contact sphere'))!;
    expect(ball.body).toBe('ball');
    const radius = spheres.contactShapes[0]!.kind === 'sphere' ? spheres.contactShapes[0]!.radius : 0;
    for (let k = 0; k < ball.positions.length; k += 3) {
      const d = Math.hypot(ball.positions[k]!, ball.positions[k + 1]!, ball.positions[k + 2]!);
      expect(Math.abs(d - radius)).toBeLessThan(1e-12);
    }
    const meshOsim = readFileSync(contact('BouncingBallModelEF.osim'), 'utf8');
    const obj = new Uint8Array(readFileSync(contact('sphere.obj')));
    const info = modelInfo(readModelText(meshOsim, 'ef.osim'), 'ef.osim', null, []);
    expect(info.contactShapes.map((g) => [g.kind, g.body, g.kind === 'mesh' ? g.file : ''])).toEqual([
      ['mesh', 'ball', 'sphere.obj'],
    ]);
    const drawn = await modelBodies(meshOsim, info, new Map([['sphere.obj', async () => obj]]));
    const mesh = drawn.asset.meshes.find((m) => m.name === 'sphere contact mesh')!;
    expect(mesh.body).toBe('ball');
    expect(mesh.positions.length).toBeGreaterThan(100);
  });
});
