// A run sampled in time, as the writers take it (the worker's recording, the CLI's run): every coordinate's
// value and speed and every muscle's activation, fiber length and tendon force, one row per sample, SI units
// (rad, m, rad/s, m/s, N) and OpenSim names.

export interface MotionSamples {
  /** Coordinate names (OpenSim's), in the order of each row of `values` and `speeds`. */
  readonly coordinates: readonly string[];
  /** Muscle names, in the order of each row of `activations`, `fiberLengths` and `forces`. */
  readonly muscles: readonly string[];
  /** Samples. */
  readonly count: number;
  /** s, increasing. */
  readonly time: ArrayLike<number>;
  /** count x coordinates, row-major: rad (m for translations). */
  readonly values: ArrayLike<number>;
  /** count x coordinates: rad/s (m/s). */
  readonly speeds: ArrayLike<number>;
  /** count x muscles. */
  readonly activations: ArrayLike<number>;
  /** count x muscles, m. */
  readonly fiberLengths: ArrayLike<number>;
  /** count x muscles, tendon force, N. */
  readonly forces: ArrayLike<number>;
}

/** Throws an Error naming the array whose length does not fit `count` and the names. */
export function checkSamples(s: MotionSamples): void {
  const nq = s.coordinates.length;
  const nm = s.muscles.length;
  if (!Number.isInteger(s.count) || s.count < 0)
    throw new Error(`samples: count ${s.count} is not a whole number`);
  const want: readonly [string, ArrayLike<number>, number][] = [
    ['time', s.time, s.count],
    ['values', s.values, s.count * nq],
    ['speeds', s.speeds, s.count * nq],
    ['activations', s.activations, s.count * nm],
    ['fiberLengths', s.fiberLengths, s.count * nm],
    ['forces', s.forces, s.count * nm],
  ];
  for (const [name, a, n] of want) {
    if (a.length !== n)
      throw new Error(`samples: ${name} holds ${a.length} numbers, ${s.count} samples need ${n}`);
  }
  for (let i = 1; i < s.count; i++) {
    if (!(s.time[i]! > s.time[i - 1]!)) {
      throw new Error(`samples: time must increase, got ${s.time[i - 1]} then ${s.time[i]} at sample ${i}`);
    }
  }
}

/**
 * A number as the files write it: the shortest text that reads back as the same double (JavaScript's
 * Number-to-String), so a file loses nothing; non-finite values are an Error naming `what`.
 */
export function formatNumber(x: number, what: string): string {
  if (!Number.isFinite(x)) throw new Error(`${what} is ${x}: the file can only hold finite numbers`);
  return Object.is(x, -0) ? '0' : String(x);
}
