// A reader for STL meshes, binary and ASCII (the format's definition: 3D Systems' "StereoLithography Interface
// Specification", 1989/1995): binary is an 80-byte header, a little-endian u32 triangle count and 50 bytes a
// triangle (normal, three vertices as float32, a u16 attribute); ASCII is `solid` ... `facet normal` / `outer
// loop` / three `vertex x y z` / `endloop` / `endfacet` ... `endsolid`. Each triangle keeps its own three
// vertices (STL shares none); the facet normals are read past (the app computes its own). Pure.
import type { TriMesh } from './ops.ts';

/** A malformed .stl; the message names the file and what was wrong. */
export class StlError extends Error {
  override name = 'StlError';
}

const HEADER = 80;
const TRIANGLE_BYTES = 50;

export function parseStl(bytes: Uint8Array, name = 'mesh.stl'): TriMesh {
  // A binary file whose header starts with "solid" exists (some writers do it): the size decides first.
  if (bytes.length >= HEADER + 4) {
    const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    const n = view.getUint32(HEADER, true);
    if (bytes.length === HEADER + 4 + TRIANGLE_BYTES * n) return binary(view, n, name);
  }
  const text = new TextDecoder().decode(bytes);
  if (!/^\s*solid/.test(text)) {
    throw new StlError(
      `${name}: neither binary STL (${bytes.length} bytes is not 84 + 50 a triangle) nor ASCII STL (no "solid")`,
    );
  }
  return ascii(text, name);
}

function binary(view: DataView, n: number, name: string): TriMesh {
  if (n === 0) throw new StlError(`${name}: no triangles`);
  const positions = new Float64Array(9 * n);
  for (let t = 0; t < n; t++) {
    const o = HEADER + 4 + TRIANGLE_BYTES * t + 12;
    for (let k = 0; k < 9; k++) {
      const x = view.getFloat32(o + 4 * k, true);
      if (!Number.isFinite(x))
        throw new StlError(`${name}: triangle ${t} has a coordinate that is not finite`);
      positions[9 * t + k] = x;
    }
  }
  return { positions, triangles: Uint32Array.from({ length: 3 * n }, (_, i) => i) };
}

function ascii(text: string, name: string): TriMesh {
  const positions: number[] = [];
  const lines = text.split(/\r?\n/);
  let inLoop = 0;
  for (let l = 0; l < lines.length; l++) {
    const parts = lines[l]!.trim().split(/\s+/);
    const where = `${name} line ${l + 1}`;
    if (parts[0] === 'outer') inLoop = 0;
    else if (parts[0] === 'vertex') {
      if (parts.length !== 4) throw new StlError(`${where}: a vertex needs x y z`);
      for (let k = 1; k <= 3; k++) {
        const x = Number(parts[k]);
        if (!Number.isFinite(x)) throw new StlError(`${where}: "${parts[k]}" is not a finite coordinate`);
        positions.push(x);
      }
      inLoop++;
    } else if (parts[0] === 'endloop' && inLoop !== 3) {
      throw new StlError(`${where}: a facet has ${inLoop} vertices, not 3`);
    }
  }
  if (positions.length === 0) throw new StlError(`${name}: no triangles`);
  const n = positions.length / 3;
  return { positions: Float64Array.from(positions), triangles: Uint32Array.from({ length: n }, (_, i) => i) };
}
