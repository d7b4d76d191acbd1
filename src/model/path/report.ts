// The `geometry --poses FILE` CLI output: per pose, every muscle's MTU length and its moment arm about every
// coordinate that crosses it.
import type { AnyModel } from '../schema.ts';
import { type Coordinates, geometryAt } from './geometry.ts';

export interface MuscleGeometry {
  /** MTU length (m). */
  length: number;
  /** Moment arm (m) about each independent coordinate crossing the muscle, as OpenSim's computeMomentArm. */
  moment_arms: Record<string, number>;
}

export interface PoseReport {
  muscles: Record<string, MuscleGeometry>;
}

/** One entry of the CLI's output array; coordinates missing from q take the model default. */
export function poseReport(model: AnyModel, q: Coordinates): PoseReport {
  const geometry = geometryAt(model, q);
  const muscles: Record<string, MuscleGeometry> = {};
  for (const m of model.muscles)
    muscles[m.name] = { length: geometry.length(m), moment_arms: geometry.momentArms(m) };
  return { muscles };
}

/** The CLI's whole output for an array of poses. */
export function geometryReport(model: AnyModel, poses: readonly Coordinates[]): PoseReport[] {
  return poses.map((q) => poseReport(model, q));
}
