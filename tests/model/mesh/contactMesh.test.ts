// A ContactMesh's triangle mesh as Simbody builds it from its file (ContactGeometry_TriangleMesh.cpp and
// PolygonalMesh.cpp): quads split as (0, 1, 2) and (2, 3, 0), larger polygons fanned around their corners' mean,
// each face's area and centroid, the closedness Simbody demands; the .obj, ascii .vtp and .stl readers; and the
// model's meshes by geometry name, a missing file named.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import {
  ContactMeshError,
  contactMeshesOf,
  contactMeshFiles,
  readContactMesh,
  readMeshPolygons,
} from '../../../src/model/mesh/contactMesh.ts';
import { parseOsim } from '../../../src/model/osim/parse.ts';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));
const bytes = (text: string) => new TextEncoder().encode(text);

/** A unit cube of six outward-wound quads. */
const CUBE = [
  'v 0 0 0',
  'v 1 0 0',
  'v 1 1 0',
  'v 0 1 0',
  'v 0 0 1',
  'v 1 0 1',
  'v 1 1 1',
  'v 0 1 1',
  'f 1 4 3 2',
  'f 5 6 7 8',
  'f 1 2 6 5',
  'f 2 3 7 6',
  'f 3 4 8 7',
  'f 4 1 5 8',
].join('\n');

describe('contact meshes', () => {
  it('splits quads as Simbody does and gives each face its area and centroid', () => {
    const mesh = readContactMesh(bytes(CUBE), 'cube.obj');
    expect(mesh.areas.length).toBe(12);
    // The first quad (1 4 3 2) as (1 4 3) and (3 2 1), zero-based.
    expect(Array.from(mesh.triangles.slice(0, 6))).toEqual([0, 3, 2, 2, 1, 0]);
    expect(Array.from(mesh.areas)).toEqual(new Array(12).fill(0.5));
    // (0,0,0), (0,1,0), (1,1,0) -> (1/3, 2/3, 0); (1,1,0), (1,0,0), (0,0,0) -> (2/3, 1/3, 0).
    expect(Array.from(mesh.centroids.slice(0, 6))).toEqual([1 / 3, 2 / 3, 0, 2 / 3, 1 / 3, 0]);
    expect(mesh.centre).toEqual([0.5, 0.5, 0.5]);
    expect(mesh.radius).toBeCloseTo(Math.sqrt(3) / 2, 15);
  });

  it('fans a polygon of more than four corners around a vertex added at their mean', () => {
    // A pentagonal prism: two pentagons (radius 1, heights 0 and 2) and five quads.
    const ring = (z: number) =>
      [0, 1, 2, 3, 4].map(
        (k) => `v ${Math.cos((2 * Math.PI * k) / 5)} ${Math.sin((2 * Math.PI * k) / 5)} ${z}`,
      );
    const quads = [0, 1, 2, 3, 4].map((k) => `f ${k + 1} ${((k + 1) % 5) + 1} ${((k + 1) % 5) + 6} ${k + 6}`);
    const text = [...ring(0), ...ring(2), 'f 5 4 3 2 1', 'f 6 7 8 9 10', ...quads].join('\n');
    const mesh = readContactMesh(bytes(text), 'prism.obj');
    expect(mesh.areas.length).toBe(5 + 5 + 10);
    expect(mesh.positions.length / 3).toBe(12);
    // The bottom's centre, the mean of its corners, then its fan: (5 4 c), (4 3 c), ..., (1 5 c).
    for (let k = 0; k < 3; k++) expect(mesh.positions[30 + k]).toBeCloseTo([0, 0, 0][k]!, 15);
    expect(Array.from(mesh.triangles.slice(0, 6))).toEqual([4, 3, 10, 3, 2, 10]);
    expect(Array.from(mesh.triangles.slice(12, 15))).toEqual([0, 4, 10]);
    // A regular pentagon of circumradius 1 has area (5/2) sin 72 deg; a side is 2 sin 36 deg long.
    const pentagon = 2.5 * Math.sin((2 * Math.PI) / 5);
    const total = mesh.areas.reduce((a, b) => a + b, 0);
    expect(total).toBeCloseTo(2 * pentagon + 5 * 2 * 2 * Math.sin(Math.PI / 5), 13);
  });

  it('refuses what Simbody refuses: an open mesh, one wound both ways, a degenerate face, an unused vertex', () => {
    const open = CUBE.split('\n').slice(0, -1).join('\n');
    expect(() => readContactMesh(bytes(open), 'open.obj')).toThrow(
      /has one face only \(a contact mesh must be closed\)/,
    );
    const flipped = CUBE.replace('f 5 6 7 8', 'f 8 7 6 5');
    expect(() => readContactMesh(bytes(flipped), 'flipped.obj')).toThrow(/both run from vertex/);
    expect(() => readContactMesh(bytes(`${CUBE}\nv 2 2 2`), 'extra.obj')).toThrow(
      new ContactMeshError('extra.obj: vertex 9 is on no face'),
    );
    const flat = 'v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 3 2 1\n';
    expect(() => readContactMesh(bytes(flat), 'flat.obj')).toThrow(
      'flat.obj: face 0 is degenerate (no area)',
    );
    expect(() => readContactMesh(bytes(CUBE), 'cube.ply')).toThrow(
      'a contact mesh is an .obj, .stl, .stla or .vtp file',
    );
  });

  it('reads an ascii .vtp as written (no float rounding) and refuses other encodings, as Simbody does', () => {
    const vtp = readFileSync(here('../../fixtures/vtp/ascii.vtp'));
    const polygons = readMeshPolygons(new Uint8Array(vtp), 'ascii.vtp');
    const text = vtp.toString('utf8');
    const first = /<Points>\s*<DataArray[^>]*>\s*(\S+)/.exec(text)![1]!;
    expect(polygons.positions[0]).toBe(Number(first));
    expect(polygons.starts.length - 1).toBe(Number(/NumberOfPolys="(\d+)"/.exec(text)![1]));
    const binary = new Uint8Array(readFileSync(here('../../fixtures/vtp/binary-zlib.vtp')));
    expect(() => readMeshPolygons(binary, 'binary-zlib.vtp')).toThrow(
      /reads a contact mesh's \.vtp in ascii only/,
    );
  });

  it('merges the equal corners of an .stl into one closed mesh', () => {
    // The cube's 12 triangles as an ascii STL, each with its own three corners.
    const cube = readContactMesh(bytes(CUBE), 'cube.obj');
    const corner = (v: number) => [0, 1, 2].map((k) => cube.positions[3 * v + k]).join(' ');
    const facets = Array.from({ length: 12 }, (_, f) =>
      [
        'facet normal 0 0 0',
        'outer loop',
        ...[0, 1, 2].map((k) => `vertex ${corner(cube.triangles[3 * f + k]!)}`),
        'endloop',
        'endfacet',
      ].join('\n'),
    );
    const mesh = readContactMesh(bytes(`solid cube\n${facets.join('\n')}\nendsolid cube\n`), 'cube.stl');
    expect(mesh.positions.length / 3).toBe(8);
    expect(Array.from(mesh.areas)).toEqual(Array.from(cube.areas));
    expect(Array.from(mesh.centroids)).toEqual(Array.from(cube.centroids));
  });

  it("gives a model's ElasticFoundationForce meshes by geometry name and names a missing file", () => {
    const path = here('../../fixtures/opensim/contact/BouncingBallModelEF.osim');
    const model = parseOsim(readFileSync(path, 'utf8'), 'BouncingBallModelEF.osim');
    const files: string[] = [];
    const meshes = contactMeshesOf(
      model,
      (f) => {
        files.push(f);
        return new Uint8Array(readFileSync(here(`../../fixtures/opensim/contact/${f}`)));
      },
      'is missing',
    );
    expect(files).toEqual(['sphere.obj']);
    expect(meshes.get('sphere')!.areas.length).toBe(720);
    expect(() =>
      contactMeshesOf(model, () => null, 'was not among the files dropped with the model'),
    ).toThrow(
      new ContactMeshError(
        "ContactMesh 'sphere': its mesh file 'sphere.obj' was not among the files dropped with the model",
      ),
    );
  });

  it("names the files of an .osim text's ContactMeshes, each once, for the page to send", () => {
    const xml = readFileSync(here('../../fixtures/opensim/contact/block_on_sphere_EF.osim'), 'utf8');
    expect(contactMeshFiles(xml)).toEqual(['blockRemesh192.obj']);
    const twice = xml.replace(
      '<ContactSphere name="dome">',
      '<ContactMesh name="b"><filename> Geometry/blockRemesh192.obj </filename></ContactMesh><ContactMesh name="c"><filename>blockRemesh192.obj</filename></ContactMesh><ContactSphere name="dome">',
    );
    expect(contactMeshFiles(twice)).toEqual(['Geometry/blockRemesh192.obj', 'blockRemesh192.obj']);
    expect(contactMeshFiles('<OpenSimDocument')).toEqual([]);
  });
});
