// The bones' compact file (public/bones.bin, written by scripts/convert-bones.ts): per mesh, its vertices
// quantised to 16 bits an axis over its own bounding box and its triangles as 16- or 32-bit indices; no
// normals (the app computes them when it loads the file). Layout, little-endian:
//   "MPBONES1" | u32 header length | header (JSON, UTF-8, padded with spaces to 4 bytes) | data
// The header names the credit and licence, and each mesh: its ragdoll body, where its arrays start in the data
// (bytes, 4-aligned), its counts and its box.
import type { TriMesh } from './ops.ts';
import { bounds } from './ops.ts';

const MAGIC = 'MPBONES1';
const QUANTA = 65535;

/** One mesh in its ragdoll body's frame. */
export interface BoneMesh extends TriMesh {
  /** Where it came from, e.g. "femur_r.vtp". */
  readonly name: string;
  /** The ragdoll body that carries it (RAGDOLL_BODIES). */
  readonly body: string;
}

export interface BoneAsset {
  readonly credit: string;
  readonly license: string;
  readonly meshes: readonly BoneMesh[];
}

interface MeshEntry {
  name: string;
  body: string;
  vertices: number;
  triangles: number;
  min: [number, number, number];
  max: [number, number, number];
  positions: number;
  indices: number;
  indexBytes: 2 | 4;
}

interface Header {
  credit: string;
  license: string;
  meshes: MeshEntry[];
}

/** A malformed bones file; the message says what is wrong. */
export class BoneAssetError extends Error {
  override name = 'BoneAssetError';
}

const align4 = (n: number) => (n + 3) & ~3;

export function encodeBoneAsset(asset: BoneAsset): Uint8Array {
  const entries: MeshEntry[] = [];
  let at = 0;
  for (const m of asset.meshes) {
    const vertices = m.positions.length / 3;
    const b = bounds(m.positions);
    const indexBytes = vertices <= 65536 ? 2 : 4;
    const positions = at;
    at = align4(at + 6 * vertices);
    const indices = at;
    at = align4(at + indexBytes * m.triangles.length);
    entries.push({
      name: m.name,
      body: m.body,
      vertices,
      triangles: m.triangles.length / 3,
      min: [...b.min],
      max: [...b.max],
      positions,
      indices,
      indexBytes,
    });
  }
  const header: Header = { credit: asset.credit, license: asset.license, meshes: entries };
  let json = JSON.stringify(header);
  const encoder = new TextEncoder();
  while (encoder.encode(json).length % 4 !== 0) json += ' ';
  const head = encoder.encode(json);
  const start = 12 + head.length;
  const out = new Uint8Array(start + at);
  const view = new DataView(out.buffer);
  out.set(encoder.encode(MAGIC), 0);
  view.setUint32(8, head.length, true);
  out.set(head, 12);
  asset.meshes.forEach((m, i) => {
    const e = entries[i]!;
    for (let k = 0; k < m.positions.length; k++) {
      const a = k % 3;
      const span = e.max[a]! - e.min[a]!;
      const q = span > 0 ? Math.round(((m.positions[k]! - e.min[a]!) / span) * QUANTA) : 0;
      view.setUint16(start + e.positions + 2 * k, q, true);
    }
    for (let k = 0; k < m.triangles.length; k++) {
      const o = start + e.indices + e.indexBytes * k;
      if (e.indexBytes === 2) view.setUint16(o, m.triangles[k]!, true);
      else view.setUint32(o, m.triangles[k]!, true);
    }
  });
  return out;
}

/** Largest error of a quantised coordinate: half a quantum of the mesh's box on that axis. */
export function quantisationError(extent: number): number {
  return extent / QUANTA / 2;
}

export function decodeBoneAsset(bytes: Uint8Array): BoneAsset {
  const fail = (m: string): never => {
    throw new BoneAssetError(`bones file: ${m}`);
  };
  if (bytes.length < 12 || new TextDecoder().decode(bytes.subarray(0, 8)) !== MAGIC)
    fail(`it does not start with ${MAGIC}`);
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.length);
  const headLength = view.getUint32(8, true);
  if (12 + headLength > bytes.length) fail(`its header (${headLength} bytes) runs past the file`);
  let header: Header;
  try {
    header = JSON.parse(new TextDecoder().decode(bytes.subarray(12, 12 + headLength))) as Header;
  } catch (e) {
    return fail(`its header is not JSON (${e instanceof Error ? e.message : String(e)})`);
  }
  if (
    typeof header?.credit !== 'string' ||
    typeof header.license !== 'string' ||
    !Array.isArray(header.meshes)
  )
    fail('its header lacks credit, license or meshes');
  const start = 12 + headLength;
  const meshes = header.meshes.map((e, i): BoneMesh => {
    const where = `mesh ${i} (${String(e?.name)})`;
    const whole = (v: unknown) => Number.isSafeInteger(v) && (v as number) >= 0;
    if (typeof e?.name !== 'string' || typeof e.body !== 'string') fail(`${where}: no name or body`);
    if (
      ![e.vertices, e.triangles, e.positions, e.indices].every(whole) ||
      (e.indexBytes !== 2 && e.indexBytes !== 4)
    )
      fail(`${where}: bad counts or offsets`);
    const box = [...(e.min ?? []), ...(e.max ?? [])];
    if (box.length !== 6 || !box.every((v) => Number.isFinite(v))) fail(`${where}: bad box`);
    if (
      start + e.positions + 6 * e.vertices > bytes.length ||
      start + e.indices + e.indexBytes * 3 * e.triangles > bytes.length
    )
      fail(`${where}: its arrays run past the file`);
    const positions = new Float64Array(3 * e.vertices);
    for (let k = 0; k < positions.length; k++) {
      const a = k % 3;
      const q = view.getUint16(start + e.positions + 2 * k, true);
      positions[k] = e.min[a]! + ((e.max[a]! - e.min[a]!) * q) / QUANTA;
    }
    const triangles = new Uint32Array(3 * e.triangles);
    for (let k = 0; k < triangles.length; k++) {
      const o = start + e.indices + e.indexBytes * k;
      const v = e.indexBytes === 2 ? view.getUint16(o, true) : view.getUint32(o, true);
      if (v >= e.vertices) fail(`${where}: triangle corner ${k} is vertex ${v} of ${e.vertices}`);
      triangles[k] = v;
    }
    return { name: e.name, body: e.body, positions, triangles };
  });
  return { credit: header.credit, license: header.license, meshes };
}
