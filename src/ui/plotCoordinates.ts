// Which of a loaded model's coordinates the angle strip plots, and how: a default of at most DEFAULT_PLOTTED lines
// (each joint the muscles cross, its first free coordinate, both sides together), readable labels, a colour a
// coordinate pair (dashed on the left) and a unit each (deg for rotations, m for translations).
import type { ModelInfo } from '../host/protocol.ts';

/** Lines the strip draws for a model at the start: gait2392's strip has six (hip, knee, ankle, both sides). */
export const DEFAULT_PLOTTED = 6;
/** Lines the user may choose at most: more on a 350 px strip cannot be told apart. */
export const MAX_PLOTTED = 8;

/**
 * Okabe M., Ito K. (2008), Color Universal Design, https://jfly.uni-koeln.de/color/: the colours stay apart for
 * protanopes, deuteranopes and tritanopes (their black is left out: the charts are dark).
 */
export const OKABE_ITO = {
  orange: '#e69f00',
  skyBlue: '#56b4e9',
  bluishGreen: '#009e73',
  yellow: '#f0e442',
  blue: '#0072b2',
  vermillion: '#d55e00',
  reddishPurple: '#cc79a7',
} as const;

/** Pairs' colours in turn: gait2392's hip, knee and ankle colours first, yellow (the curves' "now" dot) last. */
export const PLOT_COLOURS: readonly string[] = [
  OKABE_ITO.orange,
  OKABE_ITO.skyBlue,
  OKABE_ITO.reddishPurple,
  OKABE_ITO.bluishGreen,
  OKABE_ITO.blue,
  OKABE_ITO.vermillion,
  OKABE_ITO.yellow,
];
/** The left side's dash (gait2392's strip dashes its left leg). */
export const LEFT_DASH = [5, 3];
/** A second round of the colours is dotted (the left side dash-dotted): a colour is never two lines alike. */
const ROUND_DASH = [1.5, 3];
const ROUND_LEFT_DASH = [6, 2, 1.5, 2];

type PlotCoordinateInfo = ModelInfo['coordinates'][number];

/**
 * A coordinate's side and its name without it: "_r"/"_l" at the end or "r_"/"l_" at the start, or inside before
 * a last word ("knee_angle_r_beta", a patella's).
 */
export function splitSide(name: string): { base: string; side: 'r' | 'l' | null } {
  const end = /^(.+)_([rl])$/i.exec(name);
  if (end) return { base: end[1]!, side: end[2]!.toLowerCase() as 'r' | 'l' };
  const start = /^([rl])_(.+)$/i.exec(name);
  if (start) return { base: start[2]!, side: start[1]!.toLowerCase() as 'r' | 'l' };
  const inside = /^(.+)_([rl])_([^_]+)$/i.exec(name);
  if (inside) return { base: `${inside[1]}_${inside[3]}`, side: inside[2]!.toLowerCase() as 'r' | 'l' };
  return { base: name, side: null };
}

/** A coordinate's name for people: "r_shoulder_elev" -> "Shoulder elev R", "pelvis_tx" -> "Pelvis tx". */
export function coordinateLabel(name: string): string {
  const { base, side } = splitSide(name);
  const words = base.replace(/_+/g, ' ').trim() || name;
  const text = words[0]!.toUpperCase() + words.slice(1);
  return side ? `${text} ${side.toUpperCase()}` : text;
}

/**
 * The coordinates plotted when a model opens (OpenSim names, in the strip's order, see plotSeries): for each joint
 * a muscle crosses, in the model's joint order, its first coordinate that is neither locked nor a coupler's
 * dependent (a rotation before a translation); those of the same name on both sides count together and are taken
 * while they fit in DEFAULT_PLOTTED lines. A model whose muscles cross no such joint: its free coordinates.
 */
export function defaultPlotted(info: ModelInfo): string[] {
  const free = info.coordinates.filter((c) => !c.locked && !c.dependent);
  const crossed = new Set(info.muscles.flatMap((m) => m.joints));
  const byJoint = new Map<string, PlotCoordinateInfo[]>();
  for (const c of free) {
    if (crossed.has(c.joint)) byJoint.set(c.joint, [...(byJoint.get(c.joint) ?? []), c]);
  }
  const firsts = [...byJoint.values()].map((cs) => cs.find((c) => c.motionType === 'rotational') ?? cs[0]!);
  const candidates = firsts.length > 0 ? firsts : free;
  const pairs = new Map<string, string[]>();
  for (const c of candidates) {
    const base = splitSide(c.name).base;
    pairs.set(base, [...(pairs.get(base) ?? []), c.name]);
  }
  const out: string[] = [];
  for (const names of pairs.values()) {
    if (out.length + names.length > DEFAULT_PLOTTED) {
      if (out.length === 0) out.push(...names.slice(0, DEFAULT_PLOTTED));
      break;
    }
    out.push(...names);
  }
  return plotSeries(info.coordinates, out).map((s) => s.name);
}

export interface PlotSeries {
  /** OpenSim name. */
  readonly name: string;
  readonly label: string;
  readonly colour: string;
  /** Dash pattern (none: solid). */
  readonly dash: readonly number[] | undefined;
  readonly unit: 'deg' | 'm';
}

/**
 * The chosen coordinates as strip lines: a pair of the same name on both sides next to each other, right before
 * left, pairs in the order of their first coordinate in the model; one colour a pair, the left dashed.
 */
export function plotSeries(
  coordinates: readonly Pick<PlotCoordinateInfo, 'name' | 'motionType'>[],
  chosen: readonly string[],
): PlotSeries[] {
  const wanted = new Set(chosen);
  const bases = new Map<string, Pick<PlotCoordinateInfo, 'name' | 'motionType'>[]>();
  for (const c of coordinates) {
    if (!wanted.has(c.name)) continue;
    const base = splitSide(c.name).base;
    bases.set(base, [...(bases.get(base) ?? []), c]);
  }
  const sideRank = (name: string) => (splitSide(name).side === 'l' ? 1 : 0);
  return [...bases.values()].flatMap((cs, k) => {
    const colour = PLOT_COLOURS[k % PLOT_COLOURS.length]!;
    const round = k >= PLOT_COLOURS.length;
    return [...cs]
      .sort((a, b) => sideRank(a.name) - sideRank(b.name))
      .map((c) => {
        const left = splitSide(c.name).side === 'l';
        return {
          name: c.name,
          label: coordinateLabel(c.name),
          colour,
          dash: round ? (left ? ROUND_LEFT_DASH : ROUND_DASH) : left ? LEFT_DASH : undefined,
          unit: c.motionType === 'translational' ? ('m' as const) : ('deg' as const),
        };
      });
  });
}
