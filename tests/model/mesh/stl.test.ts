import { describe, expect, it } from 'vitest';
import { parseStl, StlError } from '../../../src/model/mesh/stl.ts';

/** A binary STL of these triangles (9 numbers each), its header starting with "solid" as some writers do. */
function binaryStl(triangles: number[][]): Uint8Array {
  const bytes = new Uint8Array(84 + 50 * triangles.length);
  bytes.set(new TextEncoder().encode('solid but binary'));
  const view = new DataView(bytes.buffer);
  view.setUint32(80, triangles.length, true);
  triangles.forEach((t, i) => {
    t.forEach((x, k) => {
      view.setFloat32(84 + 50 * i + 12 + 4 * k, x, true);
    });
  });
  return bytes;
}

describe('parseStl', () => {
  it('reads binary STL, each triangle with its own vertices', () => {
    const mesh = parseStl(
      binaryStl([
        [0, 0, 0, 1, 0, 0, 0, 1, 0],
        [0, 0, 0, 0, 1, 0, 0, 0, 0.25],
      ]),
    );
    expect(Array.from(mesh.positions)).toEqual([0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0.25]);
    expect(Array.from(mesh.triangles)).toEqual([0, 1, 2, 3, 4, 5]);
  });

  it('reads ASCII STL', () => {
    const text = `solid t
  facet normal 0 0 1
    outer loop
      vertex 0 0 0
      vertex 1 0 0
      vertex 0 1.5e-1 0
    endloop
  endfacet
endsolid t
`;
    const mesh = parseStl(new TextEncoder().encode(text));
    expect(Array.from(mesh.positions)).toEqual([0, 0, 0, 1, 0, 0, 0, 0.15, 0]);
    expect(Array.from(mesh.triangles)).toEqual([0, 1, 2]);
  });

  it('says what is wrong', () => {
    expect(() => parseStl(new Uint8Array(10), 'x.stl')).toThrow(
      new StlError(
        'x.stl: neither binary STL (10 bytes is not 84 + 50 a triangle) nor ASCII STL (no "solid")',
      ),
    );
    const two =
      'solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\nendsolid\n';
    expect(() => parseStl(new TextEncoder().encode(two), 'x.stl')).toThrow(
      'x.stl line 6: a facet has 2 vertices, not 3',
    );
  });
});
