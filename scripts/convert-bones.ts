// Converts OpenSim's bone meshes (.vtp) into the app's compact bones file, placed on the ragdoll's bodies:
// gait2392's legs, pelvis, spine, ribs, skull and jaw on their bodies, arm26's right arm fitted to both of the
// ragdoll's arms (mirrored for the left). Each placed mesh is simplified by vertex clustering on a grid of
// --cell metres into public/bones.bin (drawn where a GPU draws), and of --software-cell metres into
// public/bones-software.bin (drawn by a software rasteriser, SwiftShader, whose cost grows with the triangles).
// Usage: npx tsx scripts/convert-bones.ts [--opensim ../shared/opensim] [--cell 0.004] [--software-cell 0.022]
//   [--out public]
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { inflateSync } from 'node:zlib';
import { parseModel } from '../src/model/load.ts';
import { vec3 } from '../src/model/math/vec3.ts';
import { attachedMeshes, jointParentFrame } from '../src/model/mesh/attached.ts';
import { type BoneMesh, encodeBoneAsset } from '../src/model/mesh/boneAsset.ts';
import { centroid, clusterVertices, mergeMeshes, placeMesh } from '../src/model/mesh/ops.ts';
import { ragdollBones, type SourceMesh } from '../src/model/mesh/ragdollBones.ts';
import { parseVtp } from '../src/model/mesh/vtp.ts';
import { buildRagdollSpec } from '../src/model/ragdoll/spec.ts';

/** The credit the meshes' distribution asks for (../shared/opensim/README.md), and the arm's model's. */
export const BONES_CREDIT =
  'Bone geometry from the OpenSim models (gait2392: Delp et al. 1990; Anderson & Pandy 1999/2001; Thelen, Seth, ' +
  'Anderson, Delp), OpenSim / Stanford University, CC BY 3.0; arms from OpenSim arm26 (The OpenSim Development ' +
  'Team: Reinbolt, Seth, Habib, Hamner, after Holzbaur et al. 2005), CC BY 3.0';
const LICENSE = 'Creative Commons Attribution 3.0, http://creativecommons.org/licenses/by/3.0/';
/** The wrist's centre, which arm26 lacks: the middle of the proximal carpal row that the radius carries. */
const WRIST_BONES = ['arm_r_lunate.vtp', 'arm_r_scaphoid.vtp'];
const GIRDLE_BONES = ['ground_r_clavicle.vtp', 'ground_r_scapula.vtp'];

function flag(args: string[], name: string, fallback: string): string {
  const at = args.indexOf(name);
  if (at < 0) return fallback;
  const value = args[at + 1];
  if (value === undefined) throw new Error(`${name} needs a value`);
  return value;
}

async function sources(osimPath: string, geometry: string, bodies: ReadonlySet<string> | null) {
  const out: SourceMesh[] = [];
  for (const attached of attachedMeshes(readFileSync(osimPath, 'utf8'))) {
    if (bodies && !bodies.has(attached.body)) continue;
    const file = join(geometry, attached.file);
    const mesh = await parseVtp(new Uint8Array(readFileSync(file)), {
      name: file,
      decompress: (block) => new Uint8Array(inflateSync(block)),
    });
    out.push({ attached, mesh });
  }
  return out;
}

async function main(argv: string[]): Promise<void> {
  const opensim = flag(argv, '--opensim', '../shared/opensim');
  const out = flag(argv, '--out', 'public');
  const cells = {
    'bones.bin': Number(flag(argv, '--cell', '0.004')),
    'bones-software.bin': Number(flag(argv, '--software-cell', '0.022')),
  };
  for (const [file, cell] of Object.entries(cells))
    if (!(cell > 0)) throw new Error(`the cell for ${file}, ${cell}: not a positive size in metres`);
  const geometry = join(opensim, 'Geometry');
  const model = parseModel(JSON.parse(readFileSync('public/muscles.json', 'utf8')));
  const spec = buildRagdollSpec(model);

  const gait = await sources(join(opensim, 'gait2392_thelen2003muscle.osim'), geometry, null);
  const armPath = join(opensim, 'arm26.osim');
  const armMeshes = await sources(armPath, geometry, new Set(['base', 'r_humerus', 'r_ulna_radius_hand']));
  const elbow = jointParentFrame(readFileSync(armPath, 'utf8'), 'r_elbow');
  if (elbow.body !== 'r_humerus') throw new Error(`arm26's r_elbow hangs on ${elbow.body}, not r_humerus`);
  const shoulder = jointParentFrame(readFileSync(armPath, 'utf8'), 'r_shoulder');
  if (shoulder.body !== 'base') throw new Error(`arm26's r_shoulder hangs on ${shoulder.body}, not base`);
  // Of the thorax (base) only the shoulder girdle: gait2392 has its own ribs, spine and skull.
  const girdle = armMeshes.filter(
    (s) => s.attached.body === 'base' && GIRDLE_BONES.includes(s.attached.file),
  );
  if (girdle.length !== GIRDLE_BONES.length) throw new Error(`arm26 lacks ${GIRDLE_BONES.join(' or ')}`);
  const forearm = armMeshes.filter((s) => s.attached.body === 'r_ulna_radius_hand');
  const carpals = forearm.filter((s) => WRIST_BONES.includes(s.attached.file));
  if (carpals.length !== WRIST_BONES.length) throw new Error(`arm26 lacks ${WRIST_BONES.join(' or ')}`);
  const w = centroid(mergeMeshes(carpals.map((s) => placeMesh(s.mesh, s.attached.scale, s.attached.offset))));

  const placed = ragdollBones(spec, gait, {
    humerus: armMeshes.filter((s) => s.attached.body === 'r_humerus'),
    forearm,
    elbow: elbow.offset.translation,
    wrist: vec3(w[0], w[1], w[2]),
    girdle,
    shoulder: shoulder.offset.translation,
  });
  for (const [file, cell] of Object.entries(cells)) {
    const meshes: BoneMesh[] = [];
    const perBody = new Map<string, { before: number; after: number }>();
    for (const m of placed) {
      const simple = clusterVertices(m, cell);
      const row = perBody.get(m.body) ?? { before: 0, after: 0 };
      row.before += m.triangles.length / 3;
      row.after += simple.triangles.length / 3;
      perBody.set(m.body, row);
      if (simple.triangles.length > 0) meshes.push({ name: m.name, body: m.body, ...simple });
    }
    const bytes = encodeBoneAsset({ credit: BONES_CREDIT, license: LICENSE, meshes });
    const path = join(out, file);
    writeFileSync(path, bytes);
    const rows = [...perBody].map(([body, row]) => `${body} ${row.before} -> ${row.after}`);
    console.error(`triangles: ${rows.join(', ')}`);
    const total = meshes.reduce((s, m) => s + m.triangles.length / 3, 0);
    const vertices = meshes.reduce((s, m) => s + m.positions.length / 3, 0);
    console.error(
      `${path}: ${meshes.length} meshes, ${vertices} vertices, ${total} triangles, ${bytes.length} bytes (cell ${cell} m)`,
    );
  }
}

main(process.argv.slice(2)).catch((e: unknown) => {
  console.error(`error: ${e instanceof Error ? e.message : String(e)}`);
  process.exit(1);
});
