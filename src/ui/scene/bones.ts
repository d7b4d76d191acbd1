// The bone meshes (public/bones.bin, scripts/convert-bones.ts) as the bodies' drawn geometry: every mesh in its
// ragdoll body's frame, grouped by body in the layout's order, with normals computed here (the file holds none).
// Fetched after the first frame is on screen; until then, and in the "simple" view, the capsules stand in.
import type { SimLayout } from '../../host/protocol.ts';
import { type BoneAsset, decodeBoneAsset } from '../../model/mesh/boneAsset.ts';
import { vertexNormals } from '../../model/mesh/ops.ts';
import type { BodyGeometry } from './bodies.ts';

/**
 * The bones files, relative to the page: simplified on a 4 mm grid where a GPU draws, on a 12 mm grid for a
 * software rasteriser (SwiftShader's cost grows with the triangles; at the default view a 12 mm cell is about
 * 3 pixels).
 */
export const BONES_FILE = 'bones.bin';
export const BONES_SOFTWARE_FILE = 'bones-software.bin';

export async function loadBones(base: string, software: boolean): Promise<BoneAsset> {
  const file = software ? BONES_SOFTWARE_FILE : BONES_FILE;
  const response = await fetch(new URL(file, base));
  if (!response.ok) throw new Error(`${file}: HTTP ${response.status}`);
  return decodeBoneAsset(new Uint8Array(await response.arrayBuffer()));
}

/**
 * Whether the bones are for this layout's bodies: every body of it carries meshes of the file (the ragdoll's 13
 * do). Another model's bodies may share a name (a torso) but not its frame: those get the capsules.
 */
export function bonesFit(asset: BoneAsset, layout: SimLayout): boolean {
  const carried = new Set(asset.meshes.map((m) => m.body));
  return layout.bodies.length > 0 && layout.bodies.every((b) => carried.has(b.name));
}

/** The meshes on the layout's bodies as one vertex list (bodies the layout lacks are left out). */
export function boneGeometryOf(asset: BoneAsset, layout: SimLayout): BodyGeometry {
  const byBody = layout.bodies.map((b) => asset.meshes.filter((m) => m.body === b.name));
  const vertices = byBody.flat().reduce((s, m) => s + m.positions.length / 3, 0);
  const indices = byBody.flat().reduce((s, m) => s + m.triangles.length, 0);
  const positions = new Float32Array(3 * vertices);
  const normals = new Float32Array(3 * vertices);
  const index = new Uint32Array(indices);
  const first = new Uint32Array(layout.bodies.length + 1);
  let v = 0;
  let i = 0;
  byBody.forEach((meshes, b) => {
    first[b] = v;
    for (const m of meshes) {
      positions.set(m.positions, 3 * v);
      vertexNormals(m.positions, m.triangles, normals.subarray(3 * v, 3 * v + m.positions.length));
      for (let k = 0; k < m.triangles.length; k++) index[i++] = v + m.triangles[k]!;
      v += m.positions.length / 3;
    }
  });
  first[layout.bodies.length] = v;
  return { positions, normals, index, first };
}
