import { describe, expect, it } from 'vitest';
import { formatValue, OKABE_ITO } from '../../src/ui/plots.ts';

describe('plots', () => {
  it('legend values carry their unit, a dash where there is no value', () => {
    expect(formatValue(-12.345, 1, 'deg')).toBe('-12.3 deg');
    expect(formatValue(-12.345, 1, '°')).toBe('-12.3°');
    expect(formatValue(1.5, 2, 's')).toBe('1.50 s');
    expect(formatValue(0.25, 3, '')).toBe('0.250');
    expect(formatValue(-0.0001, 1, 'N')).toBe('0.0 N');
    expect(formatValue(-0.05, 1, 'N')).toBe('-0.1 N');
    expect(formatValue(-0, 0, 'N')).toBe('0 N');
    for (const v of [null, undefined, Number.NaN, Number.POSITIVE_INFINITY])
      expect(formatValue(v, 1, 'deg')).toBe('–');
  });

  it("the palette is Okabe and Ito's, black left out", () => {
    expect(Object.values(OKABE_ITO)).toEqual([
      '#e69f00',
      '#56b4e9',
      '#009e73',
      '#f0e442',
      '#0072b2',
      '#d55e00',
      '#cc79a7',
    ]);
  });
});
