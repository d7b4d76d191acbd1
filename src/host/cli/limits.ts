// What one CLI command may ask for, refused before anything runs: its JSON output has to fit in one string
// (V8's longest is 2^29 - 24 characters, about 537 MB) and its work in minutes, not weeks. Each reason gives the
// limit. Sizes per item were measured on this model's output (gait2392: 31 columns, 92 muscles).
import { CliError } from './io.ts';

/** Most rows `run` and `reach` print: 500k rows x 31 numbers x ~20 characters is ~310 MB, under V8's string limit. */
export const MAX_ROWS = 500_000;
/** Most physics steps one command runs: an hour simulated at 2 ms (run: ~5 min of wall time at rtf 13). */
export const MAX_STEPS = 1_800_000;
/** Most poses `geometry` takes: ~16 kB of JSON each (92 muscles with their moment arms), ~320 MB in all. */
export const MAX_POSES = 20_000;
/** Most states `muscle` takes: ~160 bytes of JSON each, ~160 MB in all. */
export const MAX_STATES = 1_000_000;

/** Characters per number in run's rows (measured 18.3: 17 digits, sign, point, comma). */
const CHARS_PER_NUMBER = 20;
/** Characters per geometry pose (measured 15.4 k) and per muscle state (measured 154). */
const CHARS_PER_POSE = 16_000;
const CHARS_PER_STATE = 160;

/** Refuses a sampled run of more than MAX_ROWS rows of `columns` numbers (duration, sampleDt: as typed). */
export function checkRows(duration: string, sampleDt: string, rows: number, columns: number): void {
  if (rows <= MAX_ROWS) return;
  throw new CliError(
    `--duration ${duration} s at --sample-dt ${sampleDt} s would be ${count(rows)} rows; the limit is ${MAX_ROWS} rows (about ${megabytes(MAX_ROWS * columns * CHARS_PER_NUMBER)} MB of JSON)`,
  );
}

/** Numbers a row of run's JSON holds (time and 30 coordinates): MAX_ROWS of them make its ~310 MB. */
const JSON_ROW_NUMBERS = 31;

/**
 * Refuses a run written as a file (`--format mot|sto|csv`) of more numbers than MAX_ROWS rows of JSON hold, so
 * every format fits the same ~310 MB: `numbers` a row (sto: 231, csv: 307 for gait2392's ragdoll).
 */
export function checkFileRows(
  duration: string,
  sampleDt: string,
  rows: number,
  numbers: number,
  format: string,
): void {
  const limit = Math.floor((MAX_ROWS * JSON_ROW_NUMBERS) / numbers);
  if (rows <= limit) return;
  throw new CliError(
    `--duration ${duration} s at --sample-dt ${sampleDt} s would be ${count(rows)} rows; the limit for --format ${format} is ${limit} rows of ${numbers} numbers (about ${megabytes(MAX_ROWS * JSON_ROW_NUMBERS * CHARS_PER_NUMBER)} MB)`,
  );
}

/** Refuses more than MAX_STEPS physics steps; `asked` says what asked for them (e.g. "--duration 7200 s"). */
export function checkSteps(asked: string, steps: number, dt: number): void {
  if (steps <= MAX_STEPS) return;
  throw new CliError(
    `${asked} at the ${dt} s physics step would be ${count(steps)} steps; the limit is ${MAX_STEPS} steps (${(MAX_STEPS * dt) / 3600} h simulated)`,
  );
}

export function checkPoses(poses: number): void {
  if (poses <= MAX_POSES) return;
  throw new CliError(
    `--poses has ${count(poses)} poses; the limit is ${MAX_POSES} poses (about ${megabytes(MAX_POSES * CHARS_PER_POSE)} MB of JSON)`,
  );
}

export function checkStates(states: number): void {
  if (states <= MAX_STATES) return;
  throw new CliError(
    `--states has ${count(states)} states; the limit is ${MAX_STATES} states (about ${megabytes(MAX_STATES * CHARS_PER_STATE)} MB of JSON)`,
  );
}

/** Exact below a billion (a count just past a limit must read as past it); 1e11, 5e14 beyond. */
export function count(n: number): string {
  if (!Number.isFinite(n)) return 'more than 1.8e308';
  if (n < 1e9) return String(n);
  const [mantissa, exponent] = n.toExponential(2).split('e') as [string, string];
  return `${Number(mantissa)}e${Number(exponent)}`;
}

function megabytes(chars: number): number {
  return Math.round(chars / 1e6);
}
