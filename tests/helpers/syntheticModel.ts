// Synthetic models for the model-simulation tests: a CustomJoint's six axes (each held at 0 unless it is given a
// coordinate and a function) and a model's boilerplate around its bodies, joints and coordinates.
import { AXIS_NAMES, type Joint, type Model, type OsimFunction } from '../../src/model/schema.ts';

/** Standard gravity, m/s^2 (the models' gravity: OpenSim's default). */
export const G = 9.80665;

const UNIT_AXES: [number, number, number][] = [
  [1, 0, 0],
  [0, 1, 0],
  [0, 0, 1],
  [1, 0, 0],
  [0, 1, 0],
  [0, 0, 1],
];

/** One driven CustomJoint axis: its coordinate, its function, and its direction (default: the unit axis). */
export interface DrivenAxis {
  readonly coordinate: string;
  readonly function: OsimFunction;
  readonly axis?: [number, number, number];
}

/** A CustomJoint's spatial transform: rotation1..3 then translation1..3, each driven where `driven[i]` says. */
export function customAxes(driven: readonly (DrivenAxis | null | undefined)[]): Joint['spatialTransform'] {
  return AXIS_NAMES.map((name, i) => {
    const d = driven[i];
    return d
      ? { name, axis: d.axis ?? UNIT_AXES[i]!, coordinates: [d.coordinate], function: d.function }
      : { name, axis: UNIT_AXES[i]!, coordinates: [], function: { type: 'constant', value: 0 } };
  });
}

/** A model of these parts (no muscles unless given), gravity G along -y, named synthetic. */
export function syntheticModel(
  parts: Pick<Model, 'bodies' | 'joints' | 'coordinates'> & Partial<Pick<Model, 'muscles'>>,
): Model {
  return {
    format: 'musclepose-model',
    version: 1,
    source: { file: 'synthetic.osim', modelName: 'synthetic' },
    credits: 'test',
    publications: '',
    license: 'test',
    gravity: [0, -G, 0],
    muscles: [],
    ...parts,
  };
}
