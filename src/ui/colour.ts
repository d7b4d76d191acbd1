// Muscle colour from activation. The default is the seed report's eq. 10: C_M = C_MI - (C_MI - C_MA) a, in
// display (sRGB) values, red at rest to green fully active. The colour-blind-safe scale keeps eq. 10's form
// between two Okabe-Ito colours (blue at rest to orange fully active), which stay apart for protanopes,
// deuteranopes and tritanopes, and whose lightness rises with activation.

export type Rgb = readonly [number, number, number];

/** Seed report Table 1: "Fully inactive muscle color C_MI RGB: (1, 0, 0)". */
export const C_MI: Rgb = [1, 0, 0];
/** Seed report Table 1: "Fully active muscle color C_MA RGB: (0, 0.8, 0)". */
export const C_MA: Rgb = [0, 0.8, 0];

/** Okabe M., Ito K. (2008), Color Universal Design, https://jfly.uni-koeln.de/color/: "blue" (0, 114, 178). */
export const CB_REST: Rgb = [0, 114 / 255, 178 / 255];
/** Okabe & Ito (2008): "orange" (230, 159, 0). */
export const CB_FULL: Rgb = [230 / 255, 159 / 255, 0];

/** The muscle colour scales: `seed` (eq. 10, the default) and `cb` (colour-blind safe). URL `colour=`. */
export const COLOUR_SCALES = ['seed', 'cb'] as const;
export type ColourScale = (typeof COLOUR_SCALES)[number];

/** Each scale's colour at rest and fully active. */
export const SCALE_ENDS: Readonly<Record<ColourScale, readonly [Rgb, Rgb]>> = {
  seed: [C_MI, C_MA],
  cb: [CB_REST, CB_FULL],
};

/** A scale at activation a (clamped to 0..1; NaN counts as inactive), written to out[offset..offset+2]. */
export function scaleColour(
  scale: ColourScale,
  a: number,
  out: Float32Array | number[] = [0, 0, 0],
  offset = 0,
): typeof out {
  const [rest, full] = SCALE_ENDS[scale];
  const t = a > 0 ? Math.min(a, 1) : 0;
  out[offset] = rest[0] - (rest[0] - full[0]) * t;
  out[offset + 1] = rest[1] - (rest[1] - full[1]) * t;
  out[offset + 2] = rest[2] - (rest[2] - full[2]) * t;
  return out;
}

/** Eq. 10 for activation a (clamped to 0..1; NaN counts as inactive), written to out[offset..offset+2]. */
export function muscleColour(a: number, out: Float32Array | number[] = [0, 0, 0], offset = 0): typeof out {
  return scaleColour('seed', a, out, offset);
}

/** A display colour (0..1 a channel) as CSS `rgb(r g b)`, channels rounded to 0..255. */
export function cssColour(c: ArrayLike<number>): string {
  const byte = (v: number) => Math.round(Math.min(1, Math.max(0, v)) * 255);
  return `rgb(${byte(c[0]!)} ${byte(c[1]!)} ${byte(c[2]!)})`;
}

/** A CSS gradient of a scale from rest (left) to fully active (right), for the panel's key. */
export function scaleGradient(scale: ColourScale, stops = 5): string {
  const parts: string[] = [];
  for (let i = 0; i < stops; i++) parts.push(cssColour(scaleColour(scale, i / (stops - 1))));
  return `linear-gradient(to right, ${parts.join(', ')})`;
}

/** sRGB transfer function inverse (IEC 61966-2-1): display value -> linear, for three.js vertex colours. */
export function srgbToLinear(c: number): number {
  return c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4;
}
