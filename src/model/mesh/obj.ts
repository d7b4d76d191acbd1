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

export function parseObj(text: string, name = 'mesh.obj'): TriMesh {
  const positions: number[] = [];
  const triangles: number[] = [];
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
      for (let k = 1; k + 1 < corners.length; k++) triangles.push(corners[0]!, corners[k]!, corners[k + 1]!);
    }
  }
  if (triangles.length === 0) throw new ObjError(`${name}: no faces`);
  return { positions: Float64Array.from(positions), triangles: Uint32Array.from(triangles) };
}
