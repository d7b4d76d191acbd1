// `geometry --poses FILE|JSON`: every muscle's MTU length and moment arms at each pose.
import { geometryReport } from '../../model/path/report.ts';
import type { Model } from '../../model/schema.ts';
import { CliError, loadModel, parseFlags, readJsonArg } from './io.ts';
import { checkPoses } from './limits.ts';

export async function run(argv: readonly string[]): Promise<unknown> {
  const flags = parseFlags(argv, { poses: { required: true } });
  const model = loadModel();
  return geometryReport(model, readPoses(model, readJsonArg('poses', flags.poses)));
}

/** Checks that the input is an array of {coordinate: finite radians} objects naming known coordinates. */
export function readPoses(model: Model, input: unknown): Record<string, number>[] {
  if (!Array.isArray(input))
    throw new CliError('--poses must be a JSON array of {coordinate: radians} objects');
  checkPoses(input.length);
  const known = new Set(model.coordinates.map((c) => c.name));
  return input.map((pose, i) => {
    if (pose === null || typeof pose !== 'object' || Array.isArray(pose)) {
      throw new CliError(`--poses[${i}] must be an object mapping coordinate names to radians`);
    }
    for (const [name, value] of Object.entries(pose)) {
      if (!known.has(name)) throw new CliError(`--poses[${i}]: unknown coordinate '${name}'`);
      if (typeof value !== 'number' || !Number.isFinite(value)) {
        throw new CliError(`--poses[${i}].${name} must be a finite number of radians`);
      }
    }
    return pose as Record<string, number>;
  });
}
