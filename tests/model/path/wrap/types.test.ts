import * as v from 'valibot';
import { describe, expect, it } from 'vitest';
import {
  PathWrapSchema,
  parseQuadrant,
  parseWrapMethod,
  quadrantAxis,
  WrapObjectSchema,
} from '../../../../src/model/path/wrap/types.ts';

describe('wrap types', () => {
  it('reads every quadrant spelling OpenSim accepts and refuses others', () => {
    for (const t of ['x', '+x', 'X', '+X']) expect(parseQuadrant(t)).toBe('+x');
    for (const t of ['-y', '-Y']) expect(parseQuadrant(t)).toBe('-y');
    for (const t of ['z', '+Z']) expect(parseQuadrant(t)).toBe('+z');
    for (const t of ['all', 'ALL', 'All', 'Unassigned']) expect(parseQuadrant(t)).toBe('all');
    for (const t of ['', 'xy', 'aLL', '--x', 'w']) expect(() => parseQuadrant(t)).toThrow(`quadrant '${t}'`);
  });

  it('reads the wrap methods as OpenSim spells them', () => {
    expect(parseWrapMethod('Midpoint')).toBe('midpoint');
    expect(parseWrapMethod('AXIAL')).toBe('axial');
    expect(parseWrapMethod('Unassigned')).toBe('hybrid');
    expect(() => parseWrapMethod('hYbrid')).toThrow("wrap method 'hYbrid'");
  });

  it('gives the quadrant axis and sign', () => {
    expect(quadrantAxis('-y')).toEqual({ axis: 1, sign: -1 });
    expect(quadrantAxis('+z')).toEqual({ axis: 2, sign: 1 });
    expect(quadrantAxis('all')).toEqual({ axis: -1, sign: 0 });
  });

  it('validates wrap objects and path wraps', () => {
    const cylinder = {
      kind: 'cylinder',
      name: 'TRI',
      body: 'r_humerus',
      active: true,
      translation: [0.0028, -0.2919, -0.0069],
      xyzBodyRotation: [-0.14015, -0.00628319, 0.154985],
      quadrant: 'all',
      radius: 0.016,
      length: 0.05,
    };
    expect(v.safeParse(WrapObjectSchema, cylinder).success).toBe(true);
    expect(v.safeParse(WrapObjectSchema, { ...cylinder, radius: -1 }).success).toBe(false);
    expect(v.safeParse(WrapObjectSchema, { ...cylinder, radius: 0 }).success).toBe(true);
    const torus = { ...cylinder, kind: 'torus', radius: undefined, length: undefined, innerRadius: 0.01 };
    expect(v.safeParse(WrapObjectSchema, { ...torus, outerRadius: 0.05 }).success).toBe(true);
    const thin = v.safeParse(WrapObjectSchema, { ...torus, outerRadius: 0.01 });
    expect(thin.success).toBe(false);
    expect(thin.issues?.[0]?.message).toBe('a torus needs outer_radius above inner_radius');
    expect(v.safeParse(WrapObjectSchema, { ...cylinder, kind: 'cone' }).success).toBe(false);
    expect(v.safeParse(PathWrapSchema, { wrapObject: 'TRI', method: 'hybrid', range: [2, 3] }).success).toBe(
      true,
    );
    expect(
      v.safeParse(PathWrapSchema, { wrapObject: 'TRI', method: 'hybrid', range: [1.5, 3] }).success,
    ).toBe(false);
  });
});
