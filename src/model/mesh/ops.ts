// Triangle meshes as plain arrays, and what the bone converter does to them: place (scale, rigid transform,
// mirror), simplify by vertex clustering, merge; and the normals the app computes when it loads them.
import type { Transform } from '../math/transform.ts';

export interface TriMesh {
  /** x, y, z of every vertex. */
  readonly positions: Float64Array;
  /** Three vertex indices a triangle, counter-clockwise seen from outside. */
  readonly triangles: Uint32Array;
}

export interface Bounds {
  readonly min: readonly [number, number, number];
  readonly max: readonly [number, number, number];
}

export function bounds(positions: ArrayLike<number>): Bounds {
  const min: [number, number, number] = [Infinity, Infinity, Infinity];
  const max: [number, number, number] = [-Infinity, -Infinity, -Infinity];
  for (let k = 0; k < positions.length; k++) {
    const a = k % 3;
    const v = positions[k]!;
    if (v < min[a]!) min[a] = v;
    if (v > max[a]!) max[a] = v;
  }
  return { min, max };
}

/** Mean of the vertices. */
export function centroid(mesh: TriMesh): [number, number, number] {
  const c: [number, number, number] = [0, 0, 0];
  const n = mesh.positions.length / 3;
  for (let k = 0; k < mesh.positions.length; k++) c[k % 3]! += mesh.positions[k]! / n;
  return c;
}

/**
 * Each vertex v becomes X (s * v) (s per axis, then the rigid transform X), optionally mirrored through its
 * frame's x-y plane first (z -> -z, the left side from the right). A mirror, or an odd number of negative scale
 * factors, turns the surface inside out: the triangles are rewound to keep their outside.
 */
export function placeMesh(
  mesh: TriMesh,
  scale: readonly [number, number, number],
  x: Transform,
  mirrorZ = false,
): TriMesh {
  const r = x.rotation;
  const t = x.translation;
  const sz = mirrorZ ? -scale[2] : scale[2];
  const p = mesh.positions;
  const out = new Float64Array(p.length);
  for (let k = 0; k < p.length; k += 3) {
    const vx = scale[0] * p[k]!;
    const vy = scale[1] * p[k + 1]!;
    const vz = sz * p[k + 2]!;
    out[k] = r[0] * vx + r[1] * vy + r[2] * vz + t.x;
    out[k + 1] = r[3] * vx + r[4] * vy + r[5] * vz + t.y;
    out[k + 2] = r[6] * vx + r[7] * vy + r[8] * vz + t.z;
  }
  const flip = scale[0] * scale[1] * sz < 0;
  const triangles = Uint32Array.from(mesh.triangles);
  if (flip) {
    for (let k = 0; k < triangles.length; k += 3) {
      const b = triangles[k + 1]!;
      triangles[k + 1] = triangles[k + 2]!;
      triangles[k + 2] = b;
    }
  }
  return { positions: out, triangles };
}

/**
 * Vertex clustering (Rossignac & Borrel 1993, "Multi-resolution 3D approximations for rendering complex
 * scenes"): the vertices in each cube of side `cell` merge into their mean, and triangles that lose a corner
 * (two corners in one cube) or repeat another are dropped. Every vertex moves by less than a cube's
 * diagonal; unreferenced vertices are dropped too.
 */
export function clusterVertices(mesh: TriMesh, cell: number): TriMesh {
  if (!(cell > 0)) throw new Error(`clusterVertices: cell ${cell} m is not a positive size`);
  const p = mesh.positions;
  const n = p.length / 3;
  const cluster = new Int32Array(n);
  const cells = new Map<string, number>();
  const sums: number[] = [];
  const counts: number[] = [];
  for (let v = 0; v < n; v++) {
    // Cubes on a grid through the frame's origin: a mesh and its mirror image cluster alike.
    const key = `${Math.floor(p[3 * v]! / cell)},${Math.floor(p[3 * v + 1]! / cell)},${Math.floor(p[3 * v + 2]! / cell)}`;
    let c = cells.get(key);
    if (c === undefined) {
      c = counts.length;
      cells.set(key, c);
      counts.push(0);
      sums.push(0, 0, 0);
    }
    cluster[v] = c;
    counts[c]!++;
    sums[3 * c]! += p[3 * v]!;
    sums[3 * c + 1]! += p[3 * v + 1]!;
    sums[3 * c + 2]! += p[3 * v + 2]!;
  }
  const kept: number[] = [];
  const seen = new Set<string>();
  const t = mesh.triangles;
  for (let k = 0; k < t.length; k += 3) {
    const a = cluster[t[k]!]!;
    const b = cluster[t[k + 1]!]!;
    const c = cluster[t[k + 2]!]!;
    if (a === b || b === c || a === c) continue;
    // The same triangle wound the same way, whichever corner comes first.
    const m = Math.min(a, b, c);
    const key = m === a ? `${a},${b},${c}` : m === b ? `${b},${c},${a}` : `${c},${a},${b}`;
    if (seen.has(key)) continue;
    seen.add(key);
    kept.push(a, b, c);
  }
  // Renumber the clusters the kept triangles use, in first-use order.
  const index = new Int32Array(counts.length).fill(-1);
  const positions: number[] = [];
  const triangles = new Uint32Array(kept.length);
  for (let k = 0; k < kept.length; k++) {
    const c = kept[k]!;
    if (index[c]! < 0) {
      index[c] = positions.length / 3;
      positions.push(sums[3 * c]! / counts[c]!, sums[3 * c + 1]! / counts[c]!, sums[3 * c + 2]! / counts[c]!);
    }
    triangles[k] = index[c]!;
  }
  return { positions: Float64Array.from(positions), triangles };
}

/** One mesh of several (indices shifted). */
export function mergeMeshes(meshes: readonly TriMesh[]): TriMesh {
  const vertices = meshes.reduce((s, m) => s + m.positions.length, 0);
  const indices = meshes.reduce((s, m) => s + m.triangles.length, 0);
  const positions = new Float64Array(vertices);
  const triangles = new Uint32Array(indices);
  let v = 0;
  let i = 0;
  for (const m of meshes) {
    positions.set(m.positions, v);
    for (let k = 0; k < m.triangles.length; k++) triangles[i++] = m.triangles[k]! + v / 3;
    v += m.positions.length;
  }
  return { positions, triangles };
}

/**
 * Unit vertex normals: the sum of the adjacent triangles' area-weighted normals (their cross products),
 * normalised; a vertex on no triangle (or only degenerate ones) gets (0, 1, 0).
 */
export function vertexNormals(
  positions: ArrayLike<number>,
  triangles: ArrayLike<number>,
  out?: Float32Array,
): Float32Array {
  const normals = out ?? new Float32Array(positions.length);
  normals.fill(0);
  const sum = new Float64Array(positions.length);
  for (let k = 0; k < triangles.length; k += 3) {
    const a = 3 * triangles[k]!;
    const b = 3 * triangles[k + 1]!;
    const c = 3 * triangles[k + 2]!;
    const ux = positions[b]! - positions[a]!;
    const uy = positions[b + 1]! - positions[a + 1]!;
    const uz = positions[b + 2]! - positions[a + 2]!;
    const vx = positions[c]! - positions[a]!;
    const vy = positions[c + 1]! - positions[a + 1]!;
    const vz = positions[c + 2]! - positions[a + 2]!;
    const nx = uy * vz - uz * vy;
    const ny = uz * vx - ux * vz;
    const nz = ux * vy - uy * vx;
    for (const i of [a, b, c]) {
      sum[i]! += nx;
      sum[i + 1]! += ny;
      sum[i + 2]! += nz;
    }
  }
  for (let k = 0; k < sum.length; k += 3) {
    const l = Math.sqrt(sum[k]! * sum[k]! + sum[k + 1]! * sum[k + 1]! + sum[k + 2]! * sum[k + 2]!);
    if (l > 0) {
      normals[k] = sum[k]! / l;
      normals[k + 1] = sum[k + 1]! / l;
      normals[k + 2] = sum[k + 2]! / l;
    } else normals[k + 1] = 1;
  }
  return normals;
}
