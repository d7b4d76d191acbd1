// OpenSim's coordinates file (.mot) as OpenSim 4.6's Storage writes one for inverse kinematics: a name line,
// `version=1`, `nRows`, `nColumns`, `inDegrees=yes`, `endheader`, then tab-separated rows of time and one
// column per coordinate by its OpenSim name, rotational coordinates in degrees and translations in metres
// (OpenSim's Storage::writeHeader, opensim-core OpenSim/Common/Storage.cpp).
import type { Coordinate } from '../schema.ts';
import { checkSamples, formatNumber, type MotionSamples } from './samples.ts';

/** A column of the .mot: a coordinate's name and whether it is an angle (written in degrees). */
export interface MotColumn {
  readonly name: string;
  readonly rotational: boolean;
}

/**
 * The columns of `names`: rotational unless `coordinates` (the model's) says the coordinate is translational.
 * The ragdoll's own coordinates that gait2392 lacks (neck, shoulders, elbows) are all angles.
 */
export function motColumns(names: readonly string[], coordinates: readonly Coordinate[]): MotColumn[] {
  const translational = new Set(
    coordinates.filter((c) => c.motionType === 'translational').map((c) => c.name),
  );
  return names.map((name) => ({ name, rotational: !translational.has(name) }));
}

const DEGREES_PER_RADIAN = 180 / Math.PI;

/**
 * The .mot text of `samples`' coordinate values (every coordinate, in `samples.coordinates` order), named
 * `name` on its first line. `columns` gives each coordinate's kind (motColumns).
 */
export function writeMot(name: string, samples: MotionSamples, columns: readonly MotColumn[]): string {
  checkSamples(samples);
  checkName(name);
  const nq = samples.coordinates.length;
  if (columns.length !== nq || columns.some((c, i) => c.name !== samples.coordinates[i])) {
    throw new Error("writeMot: the columns must name the samples' coordinates, in order");
  }
  const lines = [
    name,
    'version=1',
    `nRows=${samples.count}`,
    `nColumns=${nq + 1}`,
    'inDegrees=yes',
    '',
    'Units are S.I. units (second, meters, Newtons, ...)',
    "If the header above contains a line with 'inDegrees', this indicates whether rotational values are in degrees (yes) or radians (no).",
    '',
    'endheader',
    ['time', ...columns.map((c) => c.name)].join('\t'),
  ];
  const row: string[] = new Array(nq + 1);
  for (let s = 0; s < samples.count; s++) {
    row[0] = formatNumber(samples.time[s]!, `time at sample ${s}`);
    for (let i = 0; i < nq; i++) {
      const c = columns[i]!;
      const v = samples.values[s * nq + i]!;
      row[i + 1] = formatNumber(c.rotational ? v * DEGREES_PER_RADIAN : v, `${c.name} at sample ${s}`);
    }
    lines.push(row.join('\t'));
  }
  return `${lines.join('\n')}\n`;
}

/**
 * A file's first line (its name): one line, not empty, no `=` (Storage reads `key=value` there), and not
 * a header keyword or a line of numbers, which OpenSim's readers would take for something else.
 */
export function checkName(name: string): void {
  if (
    name.trim() === '' ||
    /[\r\n=]/.test(name) ||
    /^[\s\d.,+-]+$/.test(name) ||
    /^(version|nRows|nColumns|inDegrees|endheader|name|nr|nc|datarows|datacolumns)\b/i.test(name.trim())
  ) {
    throw new Error(`${JSON.stringify(name)} cannot be the name line of an OpenSim file`);
  }
}
