// Comma-separated values (RFC 4180): a header of column names, then one line per row, CRLF line ends; a name
// holding a comma, a quote or a line break is quoted, its quotes doubled. Numbers as formatNumber writes them.
import { checkSamples, formatNumber, type MotionSamples } from './samples.ts';

/** The CSV text of `rows` (each as long as `columns`). */
export function writeCsv(columns: readonly string[], rows: readonly (readonly number[])[]): string {
  const lines = [columns.map(quote).join(',')];
  rows.forEach((row, r) => {
    if (row.length !== columns.length) {
      throw new Error(`writeCsv: row ${r} has ${row.length} numbers for ${columns.length} columns`);
    }
    lines.push(row.map((x, i) => formatNumber(x, `${columns[i]} in row ${r}`)).join(','));
  });
  return `${lines.join('\r\n')}\r\n`;
}

/** The muscle columns of samplesCsv, per muscle: `<muscle>.activation`, `.fiber_length` (m), `.tendon_force` (N). */
export const MUSCLE_CSV_COLUMNS = ['activation', 'fiber_length', 'tendon_force'] as const;

/**
 * Every sampled quantity as CSV: `time` (s), each coordinate by its name (rad, m), then each muscle's
 * MUSCLE_CSV_COLUMNS; SI units throughout, like the CLI's JSON.
 */
export function samplesCsv(samples: MotionSamples): string {
  checkSamples(samples);
  const nq = samples.coordinates.length;
  const nm = samples.muscles.length;
  const columns = [
    'time',
    ...samples.coordinates,
    ...samples.muscles.flatMap((m) => MUSCLE_CSV_COLUMNS.map((c) => `${m}.${c}`)),
  ];
  const rows: number[][] = [];
  for (let s = 0; s < samples.count; s++) {
    const row = [samples.time[s]!];
    for (let i = 0; i < nq; i++) row.push(samples.values[s * nq + i]!);
    for (let m = 0; m < nm; m++) {
      const o = s * nm + m;
      row.push(samples.activations[o]!, samples.fiberLengths[o]!, samples.forces[o]!);
    }
    rows.push(row);
  }
  return writeCsv(columns, rows);
}

function quote(name: string): string {
  return /[",\r\n]/.test(name) ? `"${name.replace(/"/g, '""')}"` : name;
}
