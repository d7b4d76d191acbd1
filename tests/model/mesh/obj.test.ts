import { describe, expect, it } from 'vitest';
import { ObjError, parseObj } from '../../../src/model/mesh/obj.ts';

describe('parseObj', () => {
  it('reads vertices and faces, fans polygons, takes v/vt/vn corners and negative indices', () => {
    const mesh = parseObj(
      [
        '# a unit square and a triangle',
        'o square',
        'v 0 0 0',
        'v 1 0 0',
        'v 1 1 0',
        'v 0 1 0.5',
        'vt 0 0',
        'vn 0 0 1',
        'f 1/1/1 2/1/1 3/1/1 4/1/1',
        'f -4 -3 -1',
        '',
      ].join('\r\n'),
    );
    expect(Array.from(mesh.positions)).toEqual([0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0.5]);
    expect(Array.from(mesh.triangles)).toEqual([0, 1, 2, 0, 2, 3, 0, 1, 3]);
  });

  it('names the file and the line of what is wrong', () => {
    expect(() => parseObj('v 0 0 0\nv 1 0 0\nf 1 2 3\n', 'bone.obj')).toThrow(
      new ObjError('bone.obj line 3: vertex 3 does not exist (2 vertices so far)'),
    );
    expect(() => parseObj('v 0 x 0\n', 'bone.obj')).toThrow(
      'bone.obj line 1: "x" is not a finite coordinate',
    );
    expect(() => parseObj('v 0 0 0\n', 'bone.obj')).toThrow('bone.obj: no faces');
  });
});
