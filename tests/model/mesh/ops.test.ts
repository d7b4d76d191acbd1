// Mesh operations of the bone converter on a real OpenSim mesh (gait2392's talus, tests/fixtures/vtp).
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import * as m3 from '../../../src/model/math/mat3.ts';
import {
  bounds,
  centroid,
  clusterVertices,
  mergeMeshes,
  placeMesh,
  type TriMesh,
  vertexNormals,
} from '../../../src/model/mesh/ops.ts';
import { parseVtp } from '../../../src/model/mesh/vtp.ts';

let talus: TriMesh;
beforeAll(async () => {
  const file = join(import.meta.dirname, '..', '..', 'fixtures', 'vtp', 'opensim-talus.vtp');
  talus = await parseVtp(new Uint8Array(readFileSync(file)));
});

/** Signed volume of a closed surface (divergence theorem): positive when the triangles face outwards. */
function volume(m: TriMesh): number {
  const p = m.positions;
  let v = 0;
  for (let k = 0; k < m.triangles.length; k += 3) {
    const [a, b, c] = [3 * m.triangles[k]!, 3 * m.triangles[k + 1]!, 3 * m.triangles[k + 2]!];
    v +=
      p[a]! * (p[b + 1]! * p[c + 2]! - p[b + 2]! * p[c + 1]!) -
      p[a + 1]! * (p[b]! * p[c + 2]! - p[b + 2]! * p[c]!) +
      p[a + 2]! * (p[b]! * p[c + 1]! - p[b + 1]! * p[c]!);
  }
  return v / 6;
}

describe('placeMesh', () => {
  it('scales per axis, then rotates and translates each vertex', () => {
    const rotation = m3.fromAxisAngle({ x: 0, y: 0, z: 1 }, Math.PI / 2);
    const placed = placeMesh(
      { positions: Float64Array.of(1, 2, 3), triangles: new Uint32Array(0) },
      [2, 3, 4],
      { rotation, translation: { x: 10, y: 20, z: 30 } },
    );
    // (2, 6, 12) turned a quarter about z: (-6, 2, 12).
    expect(placed.positions[0]).toBeCloseTo(10 - 6, 14);
    expect(placed.positions[1]).toBeCloseTo(20 + 2, 14);
    expect(placed.positions[2]).toBeCloseTo(30 + 12, 14);
  });

  it('a mirror keeps the surface facing out (the triangles are rewound)', () => {
    const identity = { rotation: m3.IDENTITY, translation: { x: 0, y: 0, z: 0 } };
    const v = volume(talus);
    expect(v).toBeGreaterThan(1e-6);
    const mirrored = placeMesh(talus, [1, 1, 1], identity, true);
    expect(volume(mirrored)).toBeCloseTo(v, 15);
    expect(mirrored.positions[2]).toBe(-talus.positions[2]!);
    const flipped = placeMesh(talus, [-1, 1, 1], identity);
    expect(volume(flipped)).toBeCloseTo(v, 15);
  });
});

describe('clusterVertices', () => {
  it('below the shortest edge it changes nothing but the vertex order', () => {
    const same = clusterVertices(talus, 1e-5);
    expect(same.triangles.length).toBe(talus.triangles.length);
    expect(same.positions.length).toBe(talus.positions.length);
    expect(volume(same)).toBeCloseTo(volume(talus), 15);
  });

  it('coarser cells make fewer triangles; every vertex stays within a cell of the surface, facing out', () => {
    const cells = [0.005, 0.008, 0.012];
    let last = talus.triangles.length;
    const b0 = bounds(talus.positions);
    for (const cell of cells) {
      const simple = clusterVertices(talus, cell);
      expect(simple.triangles.length).toBeLessThan(last);
      expect(simple.triangles.length).toBeGreaterThan(0);
      last = simple.triangles.length;
      // A cluster's mean lies inside its cube, so within the original box.
      const b = bounds(simple.positions);
      for (let a = 0; a < 3; a++) {
        expect(b.min[a]).toBeGreaterThanOrEqual(b0.min[a]! - 1e-12);
        expect(b.max[a]).toBeLessThanOrEqual(b0.max[a]! + 1e-12);
        expect(b.max[a]! - b.min[a]!).toBeGreaterThan(b0.max[a]! - b0.min[a]! - 2 * cell);
      }
      // No triangle with a repeated corner; the volume keeps its sign and roughly its size.
      for (let k = 0; k < simple.triangles.length; k += 3) {
        const [a, b2, c] = simple.triangles.subarray(k, k + 3);
        expect(a !== b2 && b2 !== c && a !== c).toBe(true);
      }
      expect(volume(simple) / volume(talus)).toBeGreaterThan(0.6);
    }
  });

  it('refuses a cell that is not a positive size', () => {
    expect(() => clusterVertices(talus, 0)).toThrow(/cell 0 m is not a positive size/);
  });
});

describe('vertexNormals', () => {
  it('unit normals pointing out of a closed bone', () => {
    const n = vertexNormals(talus.positions, talus.triangles);
    const c = centroid(talus);
    let outward = 0;
    for (let v = 0; v < talus.positions.length / 3; v++) {
      const [x, y, z] = [n[3 * v]!, n[3 * v + 1]!, n[3 * v + 2]!];
      expect(Math.hypot(x, y, z)).toBeCloseTo(1, 6);
      const d =
        x * (talus.positions[3 * v]! - c[0]) +
        y * (talus.positions[3 * v + 1]! - c[1]) +
        z * (talus.positions[3 * v + 2]! - c[2]);
      if (d > 0) outward++;
    }
    // The talus is nearly convex: almost every normal points away from its centre.
    expect(outward / (talus.positions.length / 3)).toBeGreaterThan(0.95);
  });

  it('a vertex on no triangle gets +y', () => {
    const n = vertexNormals(Float64Array.of(0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 5, 5), Uint32Array.of(0, 1, 2));
    expect([...n.subarray(0, 3)]).toEqual([0, 0, 1]);
    expect([...n.subarray(9, 12)]).toEqual([0, 1, 0]);
  });
});

it("mergeMeshes shifts the second mesh's indices past the first's vertices", () => {
  const merged = mergeMeshes([talus, talus]);
  const n = talus.positions.length / 3;
  expect(merged.positions.length).toBe(2 * talus.positions.length);
  expect(merged.triangles[talus.triangles.length]).toBe(talus.triangles[0]! + n);
  expect(volume(merged)).toBeCloseTo(2 * volume(talus), 15);
});
