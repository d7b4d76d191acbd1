// OpenSim's motion and storage files (.mot, .sto) read into a table: a header up to `endheader`, a line of
// column labels starting with `time`, then one row of numbers per time. Two header styles are read, as
// OpenSim 4.6's Storage reads them (opensim-core OpenSim/Common/Storage.cpp, parseHeaders and the legacy
// reader): OpenSim's own (`version=1`, `nRows=`, `nColumns=`, `inDegrees=yes|no`) and the older SIMM one
// (`datarows`, `datacolumns`, no `inDegrees` line). Without an `inDegrees` line, as OpenSim decides: an old
// file (no `version`, or 0) is in degrees (a SIMM motion) unless it is named .sto; an old .sto and a file of
// version >= 1 are in radians.
// Columns are separated by tabs or spaces. Labels are kept as written, each with what it holds: OpenSim 4
// state names (`/jointset/knee_r/knee_angle_r/value`, `/forceset/sar_r/activation`) are decoded here; a
// plain label may name a coordinate (the model decides: mapping.ts). Whatever is malformed is a MotionError
// naming the line and column.

/** What one column holds, as its label says. */
export type MotionQuantity =
  /** A coordinate's value: a plain label (which may or may not be a coordinate) or `/jointset/j/c/value`. */
  | { readonly kind: 'value'; readonly coordinate: string }
  /** `/jointset/j/c/speed`. */
  | { readonly kind: 'speed'; readonly coordinate: string }
  /** `/forceset/m/<state>` (activation, fiber_length, ...): a state of a force, by its name. */
  | { readonly kind: 'force'; readonly force: string; readonly state: string }
  /** Any other path-like label (`/...`): not a coordinate. */
  | { readonly kind: 'other' };

export interface Motion {
  /** The header's name (its first line, or a `name` line), '' if none. */
  readonly name: string;
  /** The header's `version=` (0 when it has none: an old or SIMM file). */
  readonly version: number;
  /** Rotational coordinates are in degrees (inDegrees=yes, or an old header without that line). */
  readonly inDegrees: boolean;
  /** Where inDegrees came from. */
  readonly degreesFrom: 'header' | 'default';
  /** Column labels after `time`, as written. */
  readonly labels: readonly string[];
  /** What each label holds (labels order). */
  readonly quantities: readonly MotionQuantity[];
  /** Time of each row, s, strictly increasing. */
  readonly time: Float64Array;
  /** rows x labels, row-major (NaN where the file wrote NaN). */
  readonly values: Float64Array;
  /** The file's line (1-based) of each row. */
  readonly rowLines: Int32Array;
  /** Things taken other than as written (a row count that disagrees with nRows, ...), one line each. */
  readonly warnings: readonly string[];
}

/** A file that is not an OpenSim motion: the line (1-based) and column (1-based, `time` is 1; 0: none). */
export class MotionError extends Error {
  override name = 'MotionError';
  constructor(
    readonly line: number,
    readonly column: number,
    readonly problem: string,
  ) {
    super(`${line > 0 ? `line ${line}${column > 0 ? `, column ${column}` : ''}: ` : ''}${problem}`);
  }
}

export interface ReadOptions {
  /** The file's name: an old header's default unit depends on it (.sto: radians, else degrees). */
  readonly fileName?: string;
}

/** A number as OpenSim writes one (decimal, exponent, nan, inf; C's strtod forms). */
const NUMBER = /^[-+]?((\d+\.?\d*|\.\d+)([eE][-+]?\d+)?|nan|inf|infinity)$/i;

function parseValue(text: string): number | null {
  if (!NUMBER.test(text)) return null;
  const lower = text.toLowerCase().replace(/^[-+]/, '');
  if (lower === 'nan') return Number.NaN;
  if (lower === 'inf' || lower === 'infinity') {
    return text.startsWith('-') ? Number.NEGATIVE_INFINITY : Number.POSITIVE_INFINITY;
  }
  return Number(text);
}

const show = (text: string) => JSON.stringify(text.length > 40 ? `${text.slice(0, 40)}...` : text);

/** What a label holds. */
export function quantityOf(label: string): MotionQuantity {
  if (!label.startsWith('/')) return { kind: 'value', coordinate: label };
  const parts = label.split('/');
  // ['', 'jointset', joint, coordinate, 'value' | 'speed'] or ['', 'forceset', force, state]
  if (parts.length === 5 && parts[1] === 'jointset' && parts[2] !== '' && parts[3] !== '') {
    if (parts[4] === 'value') return { kind: 'value', coordinate: parts[3]! };
    if (parts[4] === 'speed') return { kind: 'speed', coordinate: parts[3]! };
  }
  if (parts.length === 4 && parts[1] === 'forceset' && parts[2] !== '' && parts[3] !== '') {
    return { kind: 'force', force: parts[2]!, state: parts[3]! };
  }
  return { kind: 'other' };
}

/** Reads a .mot or .sto file's text. Throws a MotionError naming the line (and column) of what is wrong. */
export function readMotion(text: string, options: ReadOptions = {}): Motion {
  const lines = text.split(/\r\n|\n|\r/);
  const warnings: string[] = [];
  let name = '';
  let version = 0;
  let inDegrees: boolean | null = null;
  let rowsSaid: number | null = null;
  let columnsSaid: number | null = null;
  let i = 0;
  let first = true;
  /** The endheader line (1-based), 0 until found. */
  let ended = 0;
  for (; i < lines.length; i++) {
    const line = lines[i]!.trim();
    if (line === '') continue;
    const lineNo = i + 1;
    // Storage::parseHeaders: the key runs to the first space, tab or '='; the rest after them is its value.
    const m = /^([^ \t=]*)[ \t=]*(.*)$/.exec(line)!;
    const key = m[1]!;
    const rest = m[2]!;
    const whole = (what: string): number => {
      if (!/^\d+$/.test(rest))
        throw new MotionError(lineNo, 0, `${what} must be a whole number, got ${show(rest)}`);
      return Number(rest);
    };
    if (key === 'endheader') {
      ended = lineNo;
      i++;
      break;
    }
    if (key === 'name') name = rest;
    else if (key === 'nRows' || key === 'nr' || key === 'datarows') rowsSaid = whole(key);
    else if (key === 'nColumns' || key === 'nc' || key === 'datacolumns') columnsSaid = whole(key);
    else if (key === 'version') version = whole('version');
    else if (key === 'inDegrees') {
      const v = rest.toLowerCase();
      if (v === 'yes' || v === 'y') inDegrees = true;
      else if (v === 'no' || v === 'n') inDegrees = false;
      else throw new MotionError(lineNo, 0, `inDegrees must be yes or no, got ${show(rest)}`);
    } else if (line === 'Angles are in degrees.') inDegrees = true;
    else if (line === 'Angles are in radians.') inDegrees = false;
    else if (first && !line.includes('=')) name = line;
    first = false;
  }
  if (!ended) {
    throw new MotionError(0, 0, 'no "endheader" line: not an OpenSim motion or storage file (.mot, .sto)');
  }

  // Column labels: the first non-blank line after the header. Tab-separated when it has tabs (OpenSim 4's
  // files), else separated by spaces.
  while (i < lines.length && lines[i]!.trim() === '') i++;
  if (i >= lines.length) throw new MotionError(ended, 0, 'no column labels after "endheader"');
  const labelLine = i + 1;
  const rawLabels = lines[i]!.includes('\t') ? lines[i]!.split('\t') : lines[i]!.trim().split(/ +/);
  const all = rawLabels.map((l) => l.trim());
  // A trailing tab leaves an empty last label; an empty one inside the line is an error.
  while (all.length > 0 && all[all.length - 1] === '') all.pop();
  const blank = all.indexOf('');
  if (blank >= 0) throw new MotionError(labelLine, blank + 1, 'empty column label');
  if (all[0] !== 'time') {
    throw new MotionError(labelLine, 1, `the first column must be "time", got ${show(all[0] ?? '')}`);
  }
  const labels = all.slice(1);
  if (columnsSaid !== null && columnsSaid !== all.length) {
    warnings.push(
      `the header says ${columnsSaid} columns, the labels line has ${all.length}: read ${all.length}`,
    );
  }
  i++;

  const width = all.length;
  const times: number[] = [];
  const rowLines: number[] = [];
  const values: number[] = [];
  for (; i < lines.length; i++) {
    const line = lines[i]!.trim();
    if (line === '') continue;
    const lineNo = i + 1;
    const cells = line.split(/[ \t]+/);
    if (cells.length !== width) {
      throw new MotionError(
        lineNo,
        Math.min(cells.length, width) + 1,
        `${cells.length} values on this row, the labels line (line ${labelLine}) has ${width} columns`,
      );
    }
    for (let c = 0; c < width; c++) {
      const v = parseValue(cells[c]!);
      if (v === null) {
        throw new MotionError(lineNo, c + 1, `${show(cells[c]!)} is not a number (${all[c]})`);
      }
      if (c === 0) {
        if (!Number.isFinite(v)) throw new MotionError(lineNo, 1, `time ${cells[0]} is not a finite number`);
        const before = times[times.length - 1];
        if (before !== undefined && !(v > before)) {
          throw new MotionError(
            lineNo,
            1,
            `time ${cells[0]} s does not come after the row before's ${before} s (times must increase)`,
          );
        }
        times.push(v);
        rowLines.push(lineNo);
      } else values.push(v);
    }
  }
  if (times.length === 0) throw new MotionError(labelLine, 0, 'no data rows after the column labels');
  if (rowsSaid !== null && rowsSaid !== times.length) {
    warnings.push(`the header says ${rowsSaid} rows, the file has ${times.length}: read ${times.length}`);
  }

  const sto = /\.sto$/i.test(options.fileName ?? '');
  return {
    name,
    version,
    // No inDegrees line: OpenSim 4 files (version >= 1) and old .sto files are in radians, old .mot in degrees.
    inDegrees: inDegrees ?? (version < 1 && !sto),
    degreesFrom: inDegrees === null ? 'default' : 'header',
    labels,
    quantities: labels.map(quantityOf),
    time: Float64Array.from(times),
    values: Float64Array.from(values),
    rowLines: Int32Array.from(rowLines),
    warnings,
  };
}
