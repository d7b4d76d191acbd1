// `geometry [--model PATH.osim|PATH.json] --poses FILE|JSON`: every muscle's MTU length and moment arms at each
// pose. Without --model, the project's gait2392 (public/muscles.json). Poses give independent coordinates; the
// dependent ones follow their couplers, and a pose naming one is refused. Wrapped paths are wrapped, the poses in
// their order (a wrap keeps what it found at the pose before, as OpenSim's do).
import { kinematicTree } from '../../model/kinematics/tree.ts';
import { geometryReport } from '../../model/path/report.ts';
import type { AnyModel } from '../../model/schema.ts';
import { CliError, loadModel, parseFlags, readJsonArg, readModelFile } from './io.ts';
import { checkPoses } from './limits.ts';

export async function run(argv: readonly string[]): Promise<unknown> {
  const flags = parseFlags(argv, { poses: { required: true }, model: {} });
  const model: AnyModel = flags.model === undefined ? loadModel() : readModelFile(flags.model);
  return geometryReport(model, readPoses(model, readJsonArg('poses', flags.poses)));
}

/**
 * Checks that the input is an array of {coordinate: finite radians (metres)} objects naming known independent
 * coordinates.
 */
export function readPoses(model: AnyModel, input: unknown): Record<string, number>[] {
  if (!Array.isArray(input))
    throw new CliError('--poses must be a JSON array of {coordinate: radians} objects');
  checkPoses(input.length);
  const known = new Set(model.coordinates.map((c) => c.name));
  const coupledBy = new Map((model.constraints ?? []).map((c) => [c.dependent, c]));
  // Builds the tree now, so a model it cannot take (a coupler loop, a closed chain) fails before any output.
  kinematicTree(model);
  return input.map((pose, i) => {
    if (pose === null || typeof pose !== 'object' || Array.isArray(pose)) {
      throw new CliError(`--poses[${i}] must be an object mapping coordinate names to radians`);
    }
    for (const [name, value] of Object.entries(pose)) {
      if (!known.has(name)) throw new CliError(`--poses[${i}]: unknown coordinate '${name}'`);
      const coupler = coupledBy.get(name);
      if (coupler) {
        throw new CliError(
          `--poses[${i}]: '${name}' is a dependent coordinate (coupler ${coupler.name} sets it as a function of '${coupler.independent}')`,
        );
      }
      if (typeof value !== 'number' || !Number.isFinite(value)) {
        throw new CliError(`--poses[${i}].${name} must be a finite number of radians`);
      }
    }
    return pose as Record<string, number>;
  });
}
