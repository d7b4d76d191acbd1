// The meshes an .osim model hangs on its bodies: each Body's <attached_geometry>/<Mesh> (mesh_file,
// scale_factors) and the frame it hangs on (socket_frame: ".." is the body itself; otherwise a
// PhysicalOffsetFrame, resolved down to its body), and the joint frames the arm fitting reads.
import { compose, fromFrame, IDENTITY_TRANSFORM, type Transform } from '../math/transform.ts';
import { readOsimXml } from '../osim/upgrade.ts';
import { lastSegment, OsimError, optChild, vec3, type XmlNode } from '../osim/xml.ts';

export interface AttachedMesh {
  /** The Mesh element's name, e.g. "femur_r_geom_1". */
  readonly name: string;
  /** The file named in <mesh_file>, e.g. "femur_r.vtp". */
  readonly file: string;
  /** Per-axis scale applied to the mesh's points, in the frame it hangs on. */
  readonly scale: readonly [number, number, number];
  /** The body that carries it and X_body_mesh (the frame the mesh hangs on, in the body). */
  readonly body: string;
  readonly offset: Transform;
}

function walk(node: XmlNode, visit: (n: XmlNode) => void): void {
  visit(node);
  for (const c of node.children) walk(c, visit);
}

/** Like walk, with the name of the Body (or 'ground' for the Ground) each element sits in, '' outside any. */
function walkOwned(node: XmlNode, visit: (n: XmlNode, owner: string) => void, owner = ''): void {
  visit(node, owner);
  const inner = node.tag === 'Body' || node.tag === 'Ground' ? (node.attrs.name ?? owner) : owner;
  for (const c of node.children) walkOwned(c, visit, inner);
}

interface OffsetFrame {
  /** Its socket_parent's path; '..' is the body that owns it. */
  readonly parent: string;
  readonly owner: string;
  readonly offset: Transform;
}

/** Every PhysicalOffsetFrame of the model by name: its parent's path, its owner and its offset in the parent. */
function offsetFrames(root: XmlNode): Map<string, OffsetFrame> {
  const frames = new Map<string, OffsetFrame>();
  walkOwned(root, (n, owner) => {
    if (n.tag !== 'PhysicalOffsetFrame' || n.attrs.name === undefined) return;
    const parent = optChild(n, 'socket_parent')?.text;
    if (parent === undefined) throw new OsimError(`${n.where}: missing <socket_parent>`);
    const translation = optChild(n, 'translation') ? vec3(n, 'translation') : ([0, 0, 0] as const);
    const orientation = optChild(n, 'orientation') ? vec3(n, 'orientation') : ([0, 0, 0] as const);
    frames.set(n.attrs.name, {
      parent,
      owner,
      offset: fromFrame({ translation: [...translation], orientation: [...orientation] }),
    });
  });
  return frames;
}

/**
 * The meshes of every Body of the model (bodies without meshes are left out), in file order: those in a Body's
 * attached_geometry and those in the attached_geometry of a PhysicalOffsetFrame it owns (where OpenSim puts a
 * converted 3.x mesh with a transform). Meshes on the ground do not move and are left out.
 */
export function attachedMeshes(osim: string): AttachedMesh[] {
  const root = readOsimXml(osim);
  const frames = offsetFrames(root);
  const bodies = new Set<string>();
  walk(root, (n) => {
    if (n.tag === 'Body' && n.attrs.name !== undefined) bodies.add(n.attrs.name);
  });
  /** X_body_frame for a frame path seen from `body`'s geometry, with the body it resolves to. */
  const resolve = (
    body: string,
    path: string,
    where: string,
    depth = 0,
  ): { body: string; offset: Transform } => {
    if (path === '..' || path === '') return { body, offset: IDENTITY_TRANSFORM };
    const name = lastSegment(path);
    if (bodies.has(name)) return { body: name, offset: IDENTITY_TRANSFORM };
    const frame = frames.get(name);
    if (!frame || depth > 16)
      throw new OsimError(`${where}: socket_frame ${path} is no body or PhysicalOffsetFrame`);
    const up = resolve(frame.owner, frame.parent, where, depth + 1);
    return { body: up.body, offset: compose(up.offset, frame.offset) };
  };
  const out: AttachedMesh[] = [];
  walkOwned(root, (n, owner) => {
    if (n.attrs.name === undefined) return;
    if (!(n.tag === 'Body' || (n.tag === 'PhysicalOffsetFrame' && owner !== '' && owner !== 'ground')))
      return;
    // A mesh's '..' is the element that holds it: the body, or the frame (resolved down to its body).
    const holder =
      n.tag === 'Body' ? { body: n.attrs.name, path: '..' } : { body: owner, path: n.attrs.name };
    const geometry = optChild(n, 'attached_geometry');
    for (const mesh of geometry?.children.filter((c) => c.tag === 'Mesh') ?? []) {
      const file = optChild(mesh, 'mesh_file')?.text;
      if (!file) throw new OsimError(`${mesh.where}: missing <mesh_file>`);
      const scale = optChild(mesh, 'scale_factors') ? vec3(mesh, 'scale_factors') : ([1, 1, 1] as const);
      const socket = optChild(mesh, 'socket_frame')?.text ?? '..';
      const at = resolve(holder.body, socket === '..' ? holder.path : socket, mesh.where);
      if (!bodies.has(at.body)) continue;
      out.push({ name: mesh.attrs.name ?? file, file, scale: [...scale], body: at.body, offset: at.offset });
    }
  });
  return out;
}

/** A joint's parent frame: the body it is on and X_body_frame (where the joint's centre sits on its parent). */
export function jointParentFrame(osim: string, joint: string): { body: string; offset: Transform } {
  const root = readOsimXml(osim);
  let found: XmlNode | null = null;
  walk(root, (n) => {
    if (n.attrs.name === joint && /Joint$/.test(n.tag)) found = n;
  });
  const j = found as XmlNode | null;
  if (!j) throw new OsimError(`the model has no joint ${joint}`);
  const socket = optChild(j, 'socket_parent_frame')?.text;
  if (socket === undefined) throw new OsimError(`${j.where}: missing <socket_parent_frame>`);
  // Frame names repeat across joints (arm26 has two r_humerus_offset): the joint's own frames first.
  const frame = offsetFrames(j).get(lastSegment(socket)) ?? offsetFrames(root).get(lastSegment(socket));
  if (!frame) return { body: lastSegment(socket), offset: IDENTITY_TRANSFORM };
  return { body: lastSegment(frame.parent), offset: frame.offset };
}
