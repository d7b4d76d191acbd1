// A reader for Wavefront .obj meshes (the geometry part OpenSim's Mesh takes: `v` vertices and `f` faces; texture
// coordinates, normals, groups and materials are read past). Faces of more than three corners are fanned from
// their first corner, keeping the file's winding; indices are 1-based, negative ones count back from the last
// vertex read (the format's definition: Wavefront's "Object Files (.obj)", Appendix B1 of the Advanced
// Visualizer manual). Pure: no DOM, no Node API.
import type { TriMesh } from './ops.ts';

/** A malformed .obj; the message names the file and the line. */
export class ObjError extends Error {
  override name = 'ObjError';
}

/** A polygon surface: every vertex, and each face's corners (face f: corners[starts[f]] .. corners[starts[f + 1] - 1]). */
export interface PolygonMesh {
  readonly positions: Float64Array;
  readonly starts: Uint32Array;
  readonly corners: Uint32Array;
}

export function parseObj(text: string, name = 'mesh.obj'): TriMesh {
  const { positions, starts, corners } = parseObjPolygons(text, name);
  const triangles: number[] = [];
  for (let f = 0; f + 1 < starts.length; f++) {
    const first = starts[f]!;
    for (let k = first + 1; k + 1 < starts[f + 1]!; k++)
      triangles.push(corners[first]!, corners[k]!, corners[k + 1]!);
  }
  return { positions, triangles: Uint32Array.from(triangles) };
}

/** The file's vertices and faces as it gives them (each face's corners in order, not triangulated). */
export function parseObjPolygons(text: string, name = 'mesh.obj'): PolygonMesh {
  const positions: number[] = [];
  const starts: number[] = [0];
  const all: number[] = [];
  const lines = text.split(/\r?\n/);
  for (let l = 0; l < lines.length; l++) {
    const line = lines[l]!.trim();
    if (line === '' || line.startsWith('#')) continue;
    const parts = line.split(/\s+/);
    const where = `${name} line ${l + 1}`;
    if (parts[0] === 'v') {
      if (parts.length < 4) throw new ObjError(`${where}: a vertex needs x y z, got "${line}"`);
      for (let k = 1; k <= 3; k++) {
        const x = Number(parts[k]);
        if (!Number.isFinite(x)) throw new ObjError(`${where}: "${parts[k]}" is not a finite coordinate`);
        positions.push(x);
      }
    } else if (parts[0] === 'f') {
      if (parts.length < 4)
        throw new ObjError(`${where}: a face needs at least three corners, got "${line}"`);
      const count = positions.length / 3;
      const corners = parts.slice(1).map((p) => {
        const i = Number(p.split('/')[0]);
        if (!Number.isInteger(i) || i === 0) throw new ObjError(`${where}: "${p}" is not a vertex index`);
        const index = i > 0 ? i - 1 : count + i;
        if (index < 0 || index >= count) {
          throw new ObjError(`${where}: vertex ${i} does not exist (${count} vertices so far)`);
        }
        return index;
      });
      all.push(...corners);
      starts.push(all.length);
    }
  }
  if (starts.length === 1) throw new ObjError(`${name}: no faces`);
  return {
    positions: Float64Array.from(positions),
    starts: Uint32Array.from(starts),
    corners: Uint32Array.from(all),
  };
}
