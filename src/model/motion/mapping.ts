// A motion's columns onto the model and the ragdoll: which column drives each ragdoll coordinate (gait2392's,
// and the ragdoll's own neck and arm coordinates that this app's files hold) and its unit to SI (degrees become
// radians on rotational coordinates only, as OpenSim converts them), which of the file's coordinates the
// ragdoll lacks (gait2392's subtalar and mtp joints: its foot is one body), which columns are no coordinate at
// all (markers, forces, speeds), and the muscles' activations when the file has them
// (`/forceset/<muscle>/activation`). Sampling at a time interpolates linearly between rows, as OpenSim's
// Storage::getDataAtTime does.
import { type RagdollSpec, ragdollCoordinates } from '../ragdoll/spec.ts';
import type { Model } from '../schema.ts';
import { type Motion, MotionError } from './read.ts';

const DEG = Math.PI / 180;

export interface MotionMapping {
  /** The ragdoll's coordinates, in the order of `source`, `scale` and `held` (ragdollCoordinates). */
  readonly coordinates: readonly string[];
  /** Per ragdoll coordinate: the motion column (index into motion.labels) that drives it, or -1. */
  readonly source: Int32Array;
  /** Per ragdoll coordinate: factor from the file's unit to SI (pi/180 for a rotation in degrees, else 1). */
  readonly scale: Float64Array;
  /** Per ragdoll coordinate: its value where the file has no column for it (the model's default, or 0). */
  readonly held: Float64Array;
  /** Coordinates played from the file (ragdoll order). */
  readonly played: readonly string[];
  /** Model coordinates in the file that the ragdoll does not have (not played). */
  readonly lacking: readonly string[];
  /** Model coordinates the ragdoll has and the file does not: held at their defaults. */
  readonly missing: readonly string[];
  /** Per model muscle (model order): the column of its activation, or -1. */
  readonly activations: Int32Array;
  /** Whether any muscle's activation comes from the file. */
  readonly hasActivations: boolean;
  /** Columns that drive nothing here: speeds, other muscle states, markers, forces, unknown names. */
  readonly unused: readonly string[];
  /** Things taken other than as written (a column given twice, ...). */
  readonly warnings: readonly string[];
}

/**
 * Maps a motion onto the model's coordinates and muscles and the ragdoll's coordinates. Throws a MotionError
 * when no column is a coordinate of the model, or when a column that is played holds a value that is not a
 * finite number (naming its line and column).
 */
export function mapMotion(motion: Motion, model: Model, spec: RagdollSpec): MotionMapping {
  const warnings: string[] = [];
  const byName = new Map(model.coordinates.map((c) => [c.name, c]));
  const muscleIndex = new Map(model.muscles.map((m, i) => [m.name, i]));
  const ragdoll = ragdollCoordinates(model, spec);
  const inRagdoll = new Set(ragdoll);
  const column = new Map<string, number>();
  const activations = new Int32Array(model.muscles.length).fill(-1);
  const unused: string[] = [];
  const lacking: string[] = [];
  motion.quantities.forEach((q, k) => {
    const label = motion.labels[k]!;
    if (q.kind === 'value' && (byName.has(q.coordinate) || inRagdoll.has(q.coordinate))) {
      if (column.has(q.coordinate)) {
        warnings.push(
          `${q.coordinate} is given twice (columns ${column.get(q.coordinate)! + 2} and ${k + 2}): the first is played`,
        );
        return;
      }
      column.set(q.coordinate, k);
      if (!inRagdoll.has(q.coordinate)) lacking.push(q.coordinate);
      return;
    }
    if (q.kind === 'force' && q.state === 'activation' && muscleIndex.has(q.force)) {
      const m = muscleIndex.get(q.force)!;
      if (activations[m]! >= 0) {
        warnings.push(`${label} is given twice: the first is played`);
        return;
      }
      activations[m] = k;
      return;
    }
    unused.push(label);
  });
  const played = ragdoll.filter((c) => column.has(c));
  if (played.length === 0) {
    throw new MotionError(
      0,
      0,
      `no column is a coordinate of the body (expected names such as knee_angle_r or /jointset/knee_r/knee_angle_r/value; the file has ${listLabels(motion.labels)})`,
    );
  }
  const source = Int32Array.from(ragdoll, (c) => column.get(c) ?? -1);
  // The ragdoll's own coordinates (neck, shoulders, elbows: not gait2392's) are all rotations.
  const scale = Float64Array.from(ragdoll, (c) =>
    motion.inDegrees && (byName.get(c)?.motionType ?? 'rotational') === 'rotational' ? DEG : 1,
  );
  const held = Float64Array.from(ragdoll, (c) => byName.get(c)?.defaultValue ?? 0);
  // Every value that is played must be a number: the file's NaN (a gap) cannot pose a body.
  const width = motion.labels.length;
  const check = (k: number) => {
    for (let r = 0; r < motion.time.length; r++) {
      const v = motion.values[r * width + k]!;
      if (!Number.isFinite(v)) {
        throw new MotionError(motion.rowLines[r]!, k + 2, `${motion.labels[k]} is ${v}, not a finite number`);
      }
    }
  };
  for (const k of source) if (k >= 0) check(k);
  for (const k of activations) if (k >= 0) check(k);
  const missing = model.coordinates.map((c) => c.name).filter((c) => inRagdoll.has(c) && !column.has(c));
  return {
    coordinates: ragdoll,
    source,
    scale,
    held,
    played,
    lacking,
    missing,
    activations,
    hasActivations: activations.some((k) => k >= 0),
    unused,
    warnings,
  };
}

/** Up to five labels, then how many more. */
function listLabels(labels: readonly string[]): string {
  if (labels.length === 0) return 'no columns after time';
  const shown = labels.slice(0, 5).join(', ');
  return labels.length > 5 ? `${shown} and ${labels.length - 5} more` : shown;
}

/**
 * Row r and weight w such that the value at t is (1 - w) row[r] + w row[r + 1] (row r alone when w is 0, so a
 * time on a row gives that row exactly); t clamped to the file's span.
 */
export function rowAt(time: Float64Array, t: number): { row: number; weight: number } {
  const n = time.length;
  if (n === 1 || !(t > time[0]!)) return { row: 0, weight: 0 };
  if (t >= time[n - 1]!) return { row: n - 1, weight: 0 };
  // The last row whose time is <= t.
  let lo = 0;
  let hi = n - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (time[mid]! <= t) lo = mid;
    else hi = mid;
  }
  return { row: lo, weight: (t - time[lo]!) / (time[lo + 1]! - time[lo]!) };
}

/** Column k at time t, interpolated linearly (t clamped to the file's span), in the file's units. */
export function valueAt(motion: Motion, k: number, t: number): number {
  const { row, weight } = rowAt(motion.time, t);
  const width = motion.labels.length;
  const a = motion.values[row * width + k]!;
  if (weight === 0) return a;
  const b = motion.values[(row + 1) * width + k]!;
  return a + weight * (b - a);
}

/** The ragdoll's coordinates (mapping.coordinates order, SI) at time t into `out`. */
export function coordinatesAt(
  motion: Motion,
  mapping: MotionMapping,
  t: number,
  out: Float64Array,
): Float64Array {
  for (let i = 0; i < mapping.coordinates.length; i++) {
    const k = mapping.source[i]!;
    out[i] = k < 0 ? mapping.held[i]! : valueAt(motion, k, t) * mapping.scale[i]!;
  }
  return out;
}
