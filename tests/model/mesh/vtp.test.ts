// The .vtp reader against files VTK itself wrote (every encoding of vtkXMLPolyDataWriter) and OpenSim's own
// meshes, compared with what VTK read back from them (tests/fixtures/vtp/expected.json).
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { inflateSync } from 'node:zlib';
import { describe, expect, it } from 'vitest';
import { base64Bytes, parseVtp, VtpError } from '../../../src/model/mesh/vtp.ts';

const DIR = join(import.meta.dirname, '..', '..', 'fixtures', 'vtp');

interface Facts {
  points: number;
  polys: number;
  strips: number;
  triangles: number;
  bounds: number[];
  first_point: number[];
  last_point: number[];
  has_normals: boolean;
  triangle_list: number[][];
}
const expected = JSON.parse(readFileSync(join(DIR, 'expected.json'), 'utf8')) as {
  files: Record<string, Facts>;
};
const bytes = (name: string) => new Uint8Array(readFileSync(join(DIR, name)));

/** A triangle as a key that keeps its orientation: rotated so its smallest index comes first. */
function key(t: readonly number[]): string {
  const i = t.indexOf(Math.min(...t));
  return [t[i], t[(i + 1) % 3], t[(i + 2) % 3]].join(',');
}

function bounds(p: Float64Array): number[] {
  const b = [Infinity, -Infinity, Infinity, -Infinity, Infinity, -Infinity];
  for (let k = 0; k < p.length; k++) {
    const a = k % 3;
    b[2 * a] = Math.min(b[2 * a]!, p[k]!);
    b[2 * a + 1] = Math.max(b[2 * a + 1]!, p[k]!);
  }
  return b;
}

describe('parseVtp on VTK-written files', () => {
  const names = Object.keys(expected.files).filter((n) => n !== 'binary-lz4.vtp');
  it.each(names)('%s: points, triangles, bounds and normals as VTK reads them', async (name) => {
    const facts = expected.files[name]!;
    const mesh = await parseVtp(bytes(name), { name });
    expect(mesh.positions.length).toBe(3 * facts.points);
    expect(mesh.triangles.length).toBe(3 * facts.triangles);
    // Float32 in the files, read as doubles by both: the same values exactly.
    expect(bounds(mesh.positions)).toEqual(facts.bounds);
    expect([...mesh.positions.subarray(0, 3)]).toEqual(facts.first_point);
    expect([...mesh.positions.subarray(mesh.positions.length - 3)]).toEqual(facts.last_point);
    expect(mesh.normals !== null).toBe(facts.has_normals);
    if (mesh.normals) {
      for (let v = 0; v < facts.points; v++) {
        const n = mesh.normals.subarray(3 * v, 3 * v + 3);
        expect(Math.hypot(n[0]!, n[1]!, n[2]!)).toBeCloseTo(1, 5);
      }
    }
    // Triangles (not quads): the same triangles, each wound the same way as VTK's.
    if (facts.polys === facts.triangles || facts.strips > 0) {
      const ours = [];
      for (let t = 0; t < mesh.triangles.length; t += 3)
        ours.push(key([...mesh.triangles.subarray(t, t + 3)]));
      expect(ours.sort()).toEqual(facts.triangle_list.map(key).sort());
    }
  });

  it('OpenSim quads are fanned into two triangles each, as many as VTK makes', async () => {
    const mesh = await parseVtp(bytes('opensim-bofoot.vtp'));
    const facts = expected.files['opensim-bofoot.vtp']!;
    expect(facts.triangles).toBeGreaterThan(facts.polys);
    expect(mesh.triangles.length / 3).toBe(facts.triangles);
  });

  it('every encoding of the same mesh gives the same doubles and triangles', async () => {
    const reference = await parseVtp(bytes('ascii.vtp'));
    for (const name of names.filter((n) => !n.startsWith('opensim-') && !n.startsWith('strips'))) {
      const mesh = await parseVtp(bytes(name), { name });
      expect(mesh.positions).toEqual(reference.positions);
      expect(mesh.triangles).toEqual(reference.triangles);
    }
  });

  it('zlib through an injected decompressor (node:zlib) equals the built-in DecompressionStream', async () => {
    let calls = 0;
    const mesh = await parseVtp(bytes('binary-zlib.vtp'), {
      decompress: (block) => {
        calls++;
        return new Uint8Array(inflateSync(block));
      },
    });
    expect(calls).toBeGreaterThan(0);
    expect(mesh).toEqual(await parseVtp(bytes('binary-zlib.vtp')));
  });

  it('LZ4 needs an injected decompressor and says so', async () => {
    await expect(parseVtp(bytes('binary-lz4.vtp'), { name: 'hand.vtp' })).rejects.toThrow(
      /hand\.vtp: .*Points.*compressor vtkLZ4DataCompressor is not supported/,
    );
  });
});

describe('parseVtp refuses bad files, naming what is wrong', () => {
  const text = (s: string) => new TextEncoder().encode(s);
  const ascii = readFileSync(join(DIR, 'ascii.vtp'), 'utf8');

  it.each([
    ['not a VTKFile', '<Foo/>', /root element is <Foo>/],
    ['another data set type', '<VTKFile type="UnstructuredGrid"></VTKFile>', /not PolyData/],
    [
      'a connectivity index past the points',
      ascii.replace(/(Name="connectivity"[^>]*>\s*)\d+/, '$1999'),
      /index 999 .* not one of the 99 points/,
    ],
    [
      'a point too few',
      ascii.replace('NumberOfPoints="99"', 'NumberOfPoints="100"'),
      /297 values, expected 100 x 3/,
    ],
    [
      'a word that is no number',
      ascii.replace(/(NumberOfComponents="3"[^>]*>\s*)\S+/, '$1abc'),
      /"abc" \(value 0\) is not a number/,
    ],
    ['an unclosed element', ascii.replace('</Polys>', ''), /does not close/],
    [
      'an unknown type',
      ascii.replace('type="Float32"', 'type="Float16"'),
      /type="Float16" is not a VTK scalar type/,
    ],
  ])('%s', async (_what, xml, message) => {
    const error = await parseVtp(text(xml), { name: 'bad.vtp' }).catch((e: unknown) => e);
    expect(error).toBeInstanceOf(VtpError);
    expect((error as Error).message).toMatch(/^bad\.vtp: /);
    expect((error as Error).message).toMatch(message);
  });

  it('a truncated binary block', async () => {
    const binary = readFileSync(join(DIR, 'binary.vtp'), 'utf8');
    const cut = binary.replace(/(format="binary"[^>]*>\s*)(\S{12})\S+/, '$1$2');
    await expect(parseVtp(text(cut))).rejects.toThrow(/the header says \d+ bytes, the data holds/);
  });
});

describe('base64Bytes', () => {
  it('decodes runs encoded one after another (each padded) back to back, skipping whitespace', () => {
    const a = btoa('ab'); // 'YWI='
    const b = btoa('cde');
    const out = base64Bytes(`${a}\n  ${b}`, 0, a.length + 3 + b.length);
    expect(new TextDecoder().decode(out)).toBe('abcde');
  });
  it('refuses a character outside base64', () => {
    expect(() => base64Bytes('YW*=', 0, 4)).toThrow(/"\*" at character 2 is not base64/);
  });
});
