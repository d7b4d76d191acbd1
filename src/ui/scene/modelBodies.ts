// What a loaded model's bodies are drawn with: the meshes its <Mesh> elements name, where the user supplied the
// files (.vtp, .obj, .stl), placed on their frames with their scale factors; every other body with mass gets the
// ellipsoid of its inertia (the solid ellipsoid of the body's mass with the same principal moments); its
// ContactSpheres and ContactMeshes on their frames. All of it
// as a BoneAsset, so the scene draws it as it draws the ragdoll's bones (one mesh, posed on the CPU).
import type { ModelInfo } from '../../host/protocol.ts';
import { fromFrame } from '../../model/math/transform.ts';
import { attachedMeshes } from '../../model/mesh/attached.ts';
import type { BoneAsset, BoneMesh } from '../../model/mesh/boneAsset.ts';
import { parseObj } from '../../model/mesh/obj.ts';
import { placeMesh, type TriMesh } from '../../model/mesh/ops.ts';
import { parseStl } from '../../model/mesh/stl.ts';
import { parseVtp } from '../../model/mesh/vtp.ts';
import { baseName } from '../modelFolders.ts';

/** Smallest semi-axis an inertia ellipsoid is drawn with (m): a thin rod's ellipsoid stays visible. */
const MIN_SEMI_AXIS = 0.005;
/**
 * kg/m^3: an ellipsoid lighter than this (cork is about 200, a body segment about 1000) is drawn shrunk to it, its
 * shape kept. Made-up inertias imply huge ones: the dynamic walker tutorial's 0.2 g feet with moments of 2 kg m^2
 * gave a 223 m semi-axis, and the camera framed that.
 */
const MIN_DENSITY = 100;
/**
 * kg/m^3: an ellipsoid denser than this (lead is 11 300) has its short semi-axes raised to the radius of a ball of
 * its mass at 1000 kg/m^3 (water, about a body segment's). Point masses (OpenSim's pendulum tutorials' rods,
 * inertia 0) gave no volume at all and were drawn as 5 mm dots; leg6dof9musc's toes (0, 0, 9.0e-4 kg m^2) a
 * disc of no thickness.
 */
const MAX_DENSITY = 10_000;
/** kg/m^3: the density of the ball a too-dense ellipsoid's short axes are raised to. */
const BALL_DENSITY = 1000;
/**
 * How far inside its surface an ellipsoid's ring and meridian edges may lie (m): about a pixel at the start view of
 * a body's height. Each ellipsoid is cut as finely as that needs (a small one coarser, a large one finer), not all
 * at 12 segments by 8 rings (the torso's edges then lay 9 mm in): SwiftShader's cost follows the triangles
 * (Rajagopal's 22 ellipsoids cost the GPU process 3.0 ms of CPU a frame at 12 x 8, 2.3 at 10 x 6, 1.0 at 8 x 4;
 * in-page A/B, load 7). 7 mm (1866 triangles against 3696) measured 1.2 ms a frame cheaper but made the talus's
 * 16 cm ball angular where a lying body is framed; 5 mm gives 2600.
 */
const FACET_DEVIATION = 0.005;
/** Fewest and most segments around (about y) and rings from pole to pole. */
const MIN_SEGMENTS = 6;
const MAX_SEGMENTS = 16;
const MIN_RINGS = 4;
const MAX_RINGS = 12;

/** Sides of a polygon inscribed in a circle of radius r whose edges lie within `deviation` of it. */
function sidesFor(r: number, deviation: number): number {
  return Math.ceil(Math.PI / Math.acos(Math.max(-1, 1 - deviation / r)));
}

/**
 * Segments around y and rings from pole to pole for an ellipsoid of these semi-axes: the segments by the larger
 * equatorial semi-axis, the rings by the largest (a meridian is a polygon of twice the rings' sides).
 */
export function ellipsoidDivisions(axes: readonly number[]): { segments: number; rings: number } {
  const clamp = (n: number, lo: number, hi: number) => Math.min(hi, Math.max(lo, n));
  const equator = Math.max(axes[0]!, axes[2]!);
  const largest = Math.max(equator, axes[1]!);
  return {
    segments: clamp(sidesFor(equator, FACET_DEVIATION), MIN_SEGMENTS, MAX_SEGMENTS),
    rings: clamp(Math.ceil(sidesFor(largest, FACET_DEVIATION) / 2), MIN_RINGS, MAX_RINGS),
  };
}

/**
 * The semi-axes (m) of the solid ellipsoid of mass m whose moments about its axes are the body's Ixx, Iyy, Izz:
 * I_xx = m (b^2 + c^2) / 5 and its cycles, so a^2 = 5 (Iyy + Izz - Ixx) / (2 m). The products of inertia are
 * left out (the ellipsoid is drawn along the body's axes). Null for a massless body. One lighter than MIN_DENSITY
 * is shrunk to it; one denser than MAX_DENSITY (a point mass) has its short axes raised to a ball of its mass.
 */
export function inertiaSemiAxes(mass: number, inertia: readonly number[]): [number, number, number] | null {
  if (!(mass > 0)) return null;
  const [ixx, iyy, izz] = [inertia[0]!, inertia[1]!, inertia[2]!];
  const axis = (a: number, b: number, c: number) => Math.sqrt(Math.max(0, (5 * (b + c - a)) / (2 * mass)));
  let axes = [axis(ixx, iyy, izz), axis(iyy, izz, ixx), axis(izz, ixx, iyy)];
  if (((4 * Math.PI) / 3) * axes[0]! * axes[1]! * axes[2]! * MAX_DENSITY < mass) {
    const ball = Math.cbrt((3 * mass) / (4 * Math.PI * BALL_DENSITY));
    axes = axes.map((a) => Math.max(a, ball));
  }
  const volume = ((4 * Math.PI) / 3) * axes[0]! * axes[1]! * axes[2]!;
  const shrink = volume * MIN_DENSITY > mass ? Math.cbrt(mass / (MIN_DENSITY * volume)) : 1;
  const drawn = (a: number) => Math.max(MIN_SEMI_AXIS, shrink * a);
  return [drawn(axes[0]!), drawn(axes[1]!), drawn(axes[2]!)];
}

/**
 * A UV ellipsoid with these semi-axes about `centre` (one vertex at each pole), triangles wound outward, cut as
 * ellipsoidDivisions says.
 */
export function ellipsoidMesh(centre: readonly number[], axes: readonly number[]): TriMesh {
  const { segments, rings } = ellipsoidDivisions(axes);
  const at = (theta: number, phi: number) => [
    centre[0]! + axes[0]! * Math.sin(theta) * Math.cos(phi),
    centre[1]! + axes[1]! * Math.cos(theta),
    centre[2]! - axes[2]! * Math.sin(theta) * Math.sin(phi),
  ];
  const positions: number[] = [...at(0, 0)];
  for (let i = 1; i < rings; i++) {
    for (let j = 0; j < segments; j++)
      positions.push(...at((Math.PI * i) / rings, (2 * Math.PI * j) / segments));
  }
  positions.push(...at(Math.PI, 0));
  const bottom = positions.length / 3 - 1;
  /** Vertex j of ring i (1..rings-1). */
  const v = (i: number, j: number) => 1 + (i - 1) * segments + (j % segments);
  const triangles: number[] = [];
  for (let j = 0; j < segments; j++) {
    triangles.push(0, v(1, j), v(1, j + 1));
    for (let i = 1; i + 1 < rings; i++) {
      triangles.push(v(i, j), v(i + 1, j), v(i, j + 1));
      triangles.push(v(i, j + 1), v(i + 1, j), v(i + 1, j + 1));
    }
    triangles.push(v(rings - 1, j), bottom, v(rings - 1, j + 1));
  }
  return { positions: Float64Array.from(positions), triangles: Uint32Array.from(triangles) };
}

/** A mesh file's bytes read by its extension. */
export async function readMeshFile(name: string, bytes: Uint8Array): Promise<TriMesh> {
  const lower = name.toLowerCase();
  if (lower.endsWith('.vtp')) return parseVtp(bytes, { name });
  if (lower.endsWith('.obj')) return parseObj(new TextDecoder().decode(bytes), name);
  if (lower.endsWith('.stl')) return parseStl(bytes, name);
  throw new Error(`${name}: not a mesh file the app reads (.vtp, .obj, .stl)`);
}

export interface ModelBodiesResult {
  readonly asset: BoneAsset;
  /** Mesh files drawn, and the files the model names that were not supplied or could not be read (the reason). */
  readonly drawn: readonly string[];
  readonly missing: readonly string[];
  readonly failed: readonly string[];
}

/**
 * The drawn bodies of a model: its meshes from `files` (by base name, lower case) on their bodies, the inertia
 * ellipsoid on every body with mass that has none drawn.
 */
export async function modelBodies(
  osim: string,
  info: ModelInfo,
  /** A mesh file's bytes by base name; null: not there (a URL that answered 404), counted as not supplied. */
  files: ReadonlyMap<string, () => Promise<Uint8Array | null>>,
): Promise<ModelBodiesResult> {
  const meshes: BoneMesh[] = [];
  const drawn: string[] = [];
  const missing: string[] = [];
  const failed: string[] = [];
  let attached: ReturnType<typeof attachedMeshes> = [];
  try {
    attached = attachedMeshes(osim);
  } catch (e) {
    failed.push(`the model's meshes: ${e instanceof Error ? e.message : String(e)}`);
  }
  const parsed = new Map<string, Promise<TriMesh | null>>();
  for (const m of attached) {
    const key = baseName(m.file);
    const read = files.get(key);
    if (!read) {
      missing.push(m.file);
      continue;
    }
    let mesh: TriMesh | null;
    try {
      if (!parsed.has(key))
        parsed.set(
          key,
          read().then((bytes) => (bytes === null ? null : readMeshFile(m.file, bytes))),
        );
      mesh = await parsed.get(key)!;
    } catch (e) {
      failed.push(e instanceof Error ? e.message : String(e));
      continue;
    }
    if (mesh === null) {
      missing.push(m.file);
      continue;
    }
    const placed = placeMesh(mesh, m.scale, m.offset);
    meshes.push({ name: m.file, body: m.body, positions: placed.positions, triangles: placed.triangles });
    drawn.push(m.file);
  }
  const withMesh = new Set(meshes.map((m) => m.body));
  for (const b of info.bodies) {
    if (withMesh.has(b.name)) continue;
    const axes = inertiaSemiAxes(b.mass, b.inertia);
    // A massless body without a mesh is drawn as nothing (an empty entry: the view draws an asset that names
    // every body of the layout).
    const e = axes
      ? ellipsoidMesh(b.massCenter, axes)
      : { positions: new Float64Array(0), triangles: new Uint32Array(0) };
    meshes.push({
      name: `${b.name} ${axes ? 'inertia ellipsoid' : 'massless, not drawn'}`,
      body: b.name,
      ...e,
    });
  }
  // Its contact geometry too, as OpenSim's viewers draw it: a ContactSphere as its ball, a ContactMesh as its
  // file's mesh (the worker opened the model with that file, so it is there), each on its frame.
  for (const g of info.contactShapes) {
    const offset = fromFrame({
      translation: [g.location[0], g.location[1], g.location[2]],
      orientation: [g.orientation[0], g.orientation[1], g.orientation[2]],
    });
    let shape: TriMesh | null;
    if (g.kind === 'sphere') shape = ellipsoidMesh([0, 0, 0], [g.radius, g.radius, g.radius]);
    else {
      try {
        const bytes = (await files.get(baseName(g.file))?.()) ?? null;
        shape = bytes === null ? null : await readMeshFile(g.file, bytes);
      } catch (e) {
        failed.push(e instanceof Error ? e.message : String(e));
        shape = null;
      }
    }
    if (shape === null) continue;
    const placed = placeMesh(shape, [1, 1, 1], offset);
    meshes.push({
      name: `${g.name} contact ${g.kind}`,
      body: g.body,
      positions: placed.positions,
      triangles: placed.triangles,
    });
  }
  return { asset: { credit: '', license: '', meshes }, drawn, missing, failed };
}
