// Muscle colour from activation, seed report eq. 10: C_M = C_MI - (C_MI - C_MA) a, in display (sRGB) values.

export type Rgb = readonly [number, number, number];

/** Seed report Table 1: "Fully inactive muscle color C_MI RGB: (1, 0, 0)". */
export const C_MI: Rgb = [1, 0, 0];
/** Seed report Table 1: "Fully active muscle color C_MA RGB: (0, 0.8, 0)". */
export const C_MA: Rgb = [0, 0.8, 0];

/** Eq. 10 for activation a (clamped to 0..1; NaN counts as inactive), written to out[offset..offset+2]. */
export function muscleColour(a: number, out: Float32Array | number[] = [0, 0, 0], offset = 0): typeof out {
  const t = a > 0 ? Math.min(a, 1) : 0;
  out[offset] = C_MI[0] - (C_MI[0] - C_MA[0]) * t;
  out[offset + 1] = C_MI[1] - (C_MI[1] - C_MA[1]) * t;
  out[offset + 2] = C_MI[2] - (C_MI[2] - C_MA[2]) * t;
  return out;
}

/** sRGB transfer function inverse (IEC 61966-2-1): display value -> linear, for three.js vertex colours. */
export function srgbToLinear(c: number): number {
  return c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4;
}
