// A ContactMesh's triangle mesh as OpenSim 4.6 builds it: the file read as Simbody's PolygonalMesh::loadFile reads
// it (simbody SimTKcommon/Geometry/src/PolygonalMesh.cpp: .obj faces as listed; .vtp ascii only, its Points as
// written, doubles, and its Polys; .stl/.stla with equal vertices merged), then ContactGeometry::TriangleMesh's
// constructor from a PolygonalMesh (SimTKmath/Geometry/src/ContactGeometry_TriangleMesh.cpp): a triangle as it is,
// a quad as (0, 1, 2) and (2, 3, 0), a larger polygon fanned around a vertex added at its corners' mean; each
// face's normal and area from (p1 - p0) x (p2 - p0); the mesh must be closed (every edge shared by exactly two
// faces, once each way round), no face degenerate, every vertex on a face, or Simbody refuses it. An
// ElasticFoundationForce puts a spring at each face's centroid (p0 + p1 + p2) / 3 with the face's area
// (Simbody/src/ElasticFoundationForce.cpp setBodyParameters). Pure: no DOM, no Node API.
import { readOsimXml } from '../osim/upgrade.ts';
import { optChild, type XmlNode } from '../osim/xml.ts';
import type { AnyModel } from '../schema.ts';
import { type PolygonMesh, parseObjPolygons } from './obj.ts';
import { parseStl } from './stl.ts';

/** A mesh file that cannot be a contact mesh; the message names the file and what was wrong. */
export class ContactMeshError extends Error {
  override name = 'ContactMeshError';
}

/** A closed triangle mesh with its springs: per face its centroid and area (in the mesh's frame, m and m^2). */
export interface ContactTriangleMesh {
  readonly positions: Float64Array;
  /** Three vertex indices a face. */
  readonly triangles: Uint32Array;
  /** x, y, z of each face's centroid. */
  readonly centroids: Float64Array;
  readonly areas: Float64Array;
  /** Each face's unit normal, outward (the mesh turned inside out where the file winds it inward). */
  readonly normals: Float64Array;
  /** Each face's farthest corner from its centroid (m: bounds a nearest-point search). */
  readonly faceRadii: Float64Array;
  /** A sphere holding every vertex (not the smallest: it only skips pairs that cannot touch). */
  readonly centre: readonly [number, number, number];
  readonly radius: number;
}

/** The extensions PolygonalMesh::loadFile reads, lower case. */
export const CONTACT_MESH_EXTENSIONS = ['.obj', '.vtp', '.stl', '.stla'] as const;

/** A mesh file's polygons as PolygonalMesh::loadFile reads it, by its extension. */
export function readMeshPolygons(bytes: Uint8Array, file: string): PolygonMesh {
  const lower = file.toLowerCase();
  try {
    if (lower.endsWith('.obj')) return parseObjPolygons(new TextDecoder().decode(bytes), file);
    if (lower.endsWith('.vtp')) return vtpPolygons(new TextDecoder().decode(bytes), file);
    if (lower.endsWith('.stl') || lower.endsWith('.stla')) return stlPolygons(bytes, file);
  } catch (e) {
    if (e instanceof ContactMeshError) throw e;
    throw new ContactMeshError((e instanceof Error ? e.message : String(e)).split('\n')[0]!);
  }
  throw new ContactMeshError(`${file}: a contact mesh is an .obj, .stl, .stla or .vtp file`);
}

/** A mesh file as a ContactMesh's triangle mesh (readMeshPolygons, then contactTriangleMesh). */
export function readContactMesh(bytes: Uint8Array, file: string): ContactTriangleMesh {
  return contactTriangleMesh(readMeshPolygons(bytes, file), file);
}

/** ContactGeometry::TriangleMesh from a PolygonalMesh: triangulated, checked, its springs. */
export function contactTriangleMesh(mesh: PolygonMesh, file: string): ContactTriangleMesh {
  const positions = Array.from(mesh.positions);
  const triangles: number[] = [];
  const { starts, corners } = mesh;
  for (let f = 0; f + 1 < starts.length; f++) {
    const s = starts[f]!;
    const n = starts[f + 1]! - s;
    const c = (k: number) => corners[s + k]!;
    if (n < 3) continue;
    if (n === 3) triangles.push(c(0), c(1), c(2));
    else if (n === 4) triangles.push(c(0), c(1), c(2), c(2), c(3), c(0));
    else {
      let x = 0;
      let y = 0;
      let z = 0;
      for (let k = 0; k < n; k++) {
        x += positions[3 * c(k)]!;
        y += positions[3 * c(k) + 1]!;
        z += positions[3 * c(k) + 2]!;
      }
      const centre = positions.length / 3;
      positions.push(x / n, y / n, z / n);
      for (let k = 0; k < n - 1; k++) triangles.push(c(k), c(k + 1), centre);
      triangles.push(c(n - 1), c(0), centre);
    }
  }
  const vertices = positions.length / 3;
  const faces = triangles.length / 3;
  if (faces === 0) throw new ContactMeshError(`${file}: no face of three or more corners`);
  const centroids = new Float64Array(3 * faces);
  const areas = new Float64Array(faces);
  const normals = new Float64Array(3 * faces);
  const faceRadii = new Float64Array(faces);
  // Six times the enclosed volume: positive when the faces are wound outward.
  let volume = 0;
  // Each directed edge once (a closed, consistently wound mesh has each edge once each way round).
  const edges = new Map<number, number>();
  const used = new Uint8Array(vertices);
  for (let f = 0; f < faces; f++) {
    const a = triangles[3 * f]!;
    const b = triangles[3 * f + 1]!;
    const d = triangles[3 * f + 2]!;
    for (const v of [a, b, d]) {
      if (v >= vertices)
        throw new ContactMeshError(`${file}: face ${f} names vertex ${v + 1}, which does not exist`);
      used[v] = 1;
    }
    const p = (v: number, k: number) => positions[3 * v + k]!;
    const ux = p(b, 0) - p(a, 0);
    const uy = p(b, 1) - p(a, 1);
    const uz = p(b, 2) - p(a, 2);
    const wx = p(d, 0) - p(a, 0);
    const wy = p(d, 1) - p(a, 1);
    const wz = p(d, 2) - p(a, 2);
    const cx = uy * wz - uz * wy;
    const cy = uz * wx - ux * wz;
    const cz = ux * wy - uy * wx;
    const norm = Math.sqrt(cx * cx + cy * cy + cz * cz);
    if (!(norm > 0)) throw new ContactMeshError(`${file}: face ${f} is degenerate (no area)`);
    areas[f] = norm / 2;
    normals[3 * f] = cx * (1 / norm);
    normals[3 * f + 1] = cy * (1 / norm);
    normals[3 * f + 2] = cz * (1 / norm);
    volume += p(a, 0) * cx + p(a, 1) * cy + p(a, 2) * cz;
    for (let k = 0; k < 3; k++) centroids[3 * f + k] = (p(a, k) + p(b, k) + p(d, k)) / 3;
    let r2 = 0;
    for (const v of [a, b, d]) {
      const ex = p(v, 0) - centroids[3 * f]!;
      const ey = p(v, 1) - centroids[3 * f + 1]!;
      const ez = p(v, 2) - centroids[3 * f + 2]!;
      r2 = Math.max(r2, ex * ex + ey * ey + ez * ez);
    }
    faceRadii[f] = Math.sqrt(r2);
    for (const [from, to] of [
      [a, b],
      [b, d],
      [d, a],
    ] as const) {
      if (from === to) throw new ContactMeshError(`${file}: face ${f} has vertex ${from + 1} twice`);
      const key = from * vertices + to;
      if (edges.has(key)) {
        throw new ContactMeshError(
          `${file}: faces ${edges.get(key)} and ${f} both run from vertex ${from + 1} to ${to + 1} (the mesh must be closed and wound one way)`,
        );
      }
      edges.set(key, f);
    }
  }
  for (const key of edges.keys()) {
    const from = Math.floor(key / vertices);
    const to = key % vertices;
    if (!edges.has(to * vertices + from)) {
      throw new ContactMeshError(
        `${file}: the edge from vertex ${from + 1} to ${to + 1} has one face only (a contact mesh must be closed)`,
      );
    }
  }
  const unused = used.indexOf(0);
  if (unused >= 0) throw new ContactMeshError(`${file}: vertex ${unused + 1} is on no face`);
  // Wound inward: Simbody turns every face round (its first two corners swapped, its normal negated), as its
  // ray from outside onto face 0's side finds (here by the sign of the enclosed volume).
  if (volume < 0) {
    for (let f = 0; f < faces; f++) {
      const t = triangles[3 * f]!;
      triangles[3 * f] = triangles[3 * f + 1]!;
      triangles[3 * f + 1] = t;
      for (let k = 0; k < 3; k++) normals[3 * f + k] = -normals[3 * f + k]!;
    }
  }
  return {
    positions: Float64Array.from(positions),
    triangles: Uint32Array.from(triangles),
    centroids,
    areas,
    normals,
    faceRadii,
    ...bounds(positions),
  };
}

/** The centre of the vertices' box and the farthest vertex from it. */
function bounds(positions: readonly number[]): { centre: [number, number, number]; radius: number } {
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < positions.length; i++) {
    lo[i % 3] = Math.min(lo[i % 3]!, positions[i]!);
    hi[i % 3] = Math.max(hi[i % 3]!, positions[i]!);
  }
  const centre: [number, number, number] = [
    (lo[0]! + hi[0]!) / 2,
    (lo[1]! + hi[1]!) / 2,
    (lo[2]! + hi[2]!) / 2,
  ];
  let r2 = 0;
  for (let i = 0; i < positions.length; i += 3) {
    const dx = positions[i]! - centre[0];
    const dy = positions[i + 1]! - centre[1];
    const dz = positions[i + 2]! - centre[2];
    r2 = Math.max(r2, dx * dx + dy * dy + dz * dz);
  }
  return { centre, radius: Math.sqrt(r2) };
}

/**
 * PolygonalMesh::loadVtpFile: the first Piece's Points (one DataArray, format="ascii", read as written) and its
 * Polys (connectivity and offsets, ascii); other encodings are refused, as Simbody refuses them.
 */
function vtpPolygons(text: string, file: string): PolygonMesh {
  const piece = /<Piece\b([^>]*)>([\s\S]*?)<\/Piece>/.exec(text);
  if (!piece) throw new ContactMeshError(`${file}: no <Piece> in a VTK PolyData file`);
  const count = (key: string) => {
    const m = new RegExp(`\\b${key}\\s*=\\s*"([^"]*)"`).exec(piece[1]!);
    const n = Number(m?.[1]);
    if (!m || !Number.isInteger(n) || n < 0) throw new ContactMeshError(`${file}: <Piece> has no ${key}`);
    return n;
  };
  const points = count('NumberOfPoints');
  const polys = count('NumberOfPolys');
  const arrays = (tag: string) => {
    const m = new RegExp(`<${tag}\\b[^>]*>([\\s\\S]*?)</${tag}>`).exec(piece[2]!);
    if (!m) throw new ContactMeshError(`${file}: no <${tag}> in its Piece`);
    return [...m[1]!.matchAll(/<DataArray\b([^>]*)>([\s\S]*?)<\/DataArray>/g)].map((a) => {
      const attr = (key: string) => new RegExp(`\\b${key}\\s*=\\s*"([^"]*)"`).exec(a[1]!)?.[1] ?? '';
      if (attr('format') !== 'ascii') {
        throw new ContactMeshError(
          `${file}: <${tag}> DataArray '${attr('Name')}' is format="${attr('format')}"; OpenSim reads a contact mesh's .vtp in ascii only`,
        );
      }
      // The values are the text before any child element (VTK 9 adds InformationKeys after them).
      const words = a[2]!.replace(/<[\s\S]*$/, '').trim();
      const values = words === '' ? [] : words.split(/\s+/).map(Number);
      if (values.some((x) => !Number.isFinite(x)))
        throw new ContactMeshError(
          `${file}: <${tag}> DataArray '${attr('Name')}' holds a value that is not a number`,
        );
      return { name: attr('Name'), values };
    });
  };
  const coordinates = arrays('Points')[0]?.values ?? [];
  if (coordinates.length !== 3 * points)
    throw new ContactMeshError(
      `${file}: ${coordinates.length / 3} points given, NumberOfPoints is ${points}`,
    );
  const cells = arrays('Polys');
  const connectivity = cells.find((a) => a.name === 'connectivity')?.values;
  const offsets = cells.find((a) => a.name === 'offsets')?.values;
  if (!connectivity || !offsets)
    throw new ContactMeshError(`${file}: <Polys> lacks its connectivity or offsets`);
  if (offsets.length !== polys)
    throw new ContactMeshError(`${file}: ${offsets.length} offsets, NumberOfPolys is ${polys}`);
  if (connectivity.length !== (polys > 0 ? offsets[polys - 1]! : 0))
    throw new ContactMeshError(`${file}: the connectivity's length is not the last offset`);
  for (const v of connectivity)
    if (!Number.isInteger(v) || v < 0 || v >= points)
      throw new ContactMeshError(`${file}: point ${v} does not exist`);
  return {
    positions: Float64Array.from(coordinates),
    starts: Uint32Array.from([0, ...offsets]),
    corners: Uint32Array.from(connectivity),
  };
}

/** PolygonalMesh::loadStlFile: each triangle's corners, equal vertices merged (in the order first met). */
function stlPolygons(bytes: Uint8Array, file: string): PolygonMesh {
  const mesh = parseStl(bytes, file);
  const index = new Map<string, number>();
  const positions: number[] = [];
  const corners = new Uint32Array(mesh.triangles.length);
  for (let k = 0; k < mesh.triangles.length; k++) {
    const v = mesh.triangles[k]!;
    const x = mesh.positions[3 * v]!;
    const y = mesh.positions[3 * v + 1]!;
    const z = mesh.positions[3 * v + 2]!;
    const key = `${x} ${y} ${z}`;
    let i = index.get(key);
    if (i === undefined) {
      i = positions.length / 3;
      index.set(key, i);
      positions.push(x, y, z);
    }
    corners[k] = i;
  }
  const starts = new Uint32Array(mesh.triangles.length / 3 + 1);
  for (let f = 0; f < starts.length; f++) starts[f] = 3 * f;
  return { positions: Float64Array.from(positions), starts, corners };
}

/**
 * The triangle meshes of the ContactMeshes a model's ElasticFoundationForces use, by geometry name: each file's
 * bytes from `bytesOf` (null: not there, said as "its mesh file 'f' <missing>"), each file read once.
 */
export function contactMeshesOf(
  model: AnyModel,
  bytesOf: (file: string) => Uint8Array | null,
  missing: string,
): Map<string, ContactTriangleMesh> {
  const used = new Set((model.elasticForces ?? []).flatMap((f) => f.parameters.flatMap((p) => p.geometry)));
  const byFile = new Map<string, ContactTriangleMesh>();
  const out = new Map<string, ContactTriangleMesh>();
  for (const g of model.contactGeometry ?? []) {
    if (g.kind !== 'mesh' || !used.has(g.name)) continue;
    let mesh = byFile.get(g.file);
    if (mesh === undefined) {
      const bytes = bytesOf(g.file);
      if (bytes === null)
        throw new ContactMeshError(`ContactMesh '${g.name}': its mesh file '${g.file}' ${missing}`);
      try {
        mesh = readContactMesh(bytes, g.file);
      } catch (e) {
        throw new ContactMeshError(`ContactMesh '${g.name}': ${e instanceof Error ? e.message : String(e)}`);
      }
      byFile.set(g.file, mesh);
    }
    out.set(g.name, mesh);
  }
  return out;
}

/**
 * The files an .osim text's ContactMeshes name (their `filename`, as written, each once), so the page can send
 * them with the model; a text that cannot be read names none (the reader says what is wrong with it).
 */
export function contactMeshFiles(xml: string): string[] {
  // Most models have none: not parsed on the page's thread for nothing.
  if (!xml.includes('<ContactMesh')) return [];
  let root: XmlNode;
  try {
    root = readOsimXml(xml);
  } catch {
    return [];
  }
  const files = new Set<string>();
  const visit = (n: XmlNode) => {
    if (n.tag === 'ContactMesh') {
      const file = (optChild(n, 'filename')?.text ?? '').trim();
      if (file !== '') files.add(file);
    }
    for (const c of n.children) visit(c);
  };
  visit(root);
  return [...files];
}
