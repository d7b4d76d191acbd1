// OpenSim 4's states file (.sto): one column per state variable by its OpenSim 4 path
// (`/jointset/knee_r/knee_angle_r/value`, `.../speed`, `/forceset/sar_r/activation`, `/forceset/sar_r/fiber_length`),
// `inDegrees=no`, in the order and under the names `Model::getStateVariableNames()` lists for the model (its
// coordinates' value and speed, then each muscle's activation and fiber state), with the header OpenSim 4.6's
// Storage writes for a forward simulation's states. StatesTrajectory::createFromStatesStorage (opensim-core
// OpenSim/Simulation/StatesTrajectory.cpp) reads it back with no columns missing or extra, which it requires
// by default, and refuses a file in degrees.
import type { MuscleModelName } from '../muscle/choice.ts';
import type { Coordinate } from '../schema.ts';
import { checkName } from './mot.ts';
import { checkSamples, formatNumber, type MotionSamples } from './samples.ts';

/**
 * A muscle's second state in OpenSim: Thelen2003Muscle and Millard2012EquilibriumMuscle keep the fiber length,
 * DeGrooteFregly2016Muscle the tendon force over the maximum isometric force.
 */
export type FiberStateName = 'fiber_length' | 'normalized_tendon_force';

export function fiberStateName(muscleModel: MuscleModelName): FiberStateName {
  return muscleModel === 'degroote' ? 'normalized_tendon_force' : 'fiber_length';
}

/** What the states file needs of the model: its coordinates (joint, default) and its muscles' F_max. */
export interface StatesModel {
  readonly coordinates: readonly Coordinate[];
  readonly muscles: readonly { readonly name: string; readonly maxIsometricForce: number }[];
}

/** The state variables' names, in getStateVariableNames() order, after the time column. */
export function stateNames(model: StatesModel, fiberState: FiberStateName): string[] {
  const names: string[] = [];
  for (const c of model.coordinates) {
    names.push(`/jointset/${c.joint}/${c.name}/value`, `/jointset/${c.joint}/${c.name}/speed`);
  }
  for (const m of model.muscles)
    names.push(`/forceset/${m.name}/activation`, `/forceset/${m.name}/${fiberState}`);
  return names;
}

/**
 * The .sto text of `samples` for `model`: every state variable of the model, a coordinate the samples lack
 * (gait2392's subtalar and mtp joints, which the ragdoll does not have) at its default value with speed 0;
 * the samples' coordinates the model lacks (the ragdoll's neck and arms) are not written, since OpenSim
 * would refuse them as extra columns. Every muscle of the model must be in the samples.
 */
export function writeSto(
  name: string,
  model: StatesModel,
  samples: MotionSamples,
  fiberState: FiberStateName,
): string {
  checkSamples(samples);
  checkName(name);
  const nq = samples.coordinates.length;
  const nm = samples.muscles.length;
  const qIndex = model.coordinates.map((c) => samples.coordinates.indexOf(c.name));
  const mIndex = model.muscles.map((m) => {
    const i = samples.muscles.indexOf(m.name);
    if (i < 0) throw new Error(`writeSto: the samples have no muscle ${m.name} of the model`);
    return i;
  });
  const labels = ['time', ...stateNames(model, fiberState)];
  const lines = [
    name,
    'version=1',
    `nRows=${samples.count}`,
    `nColumns=${labels.length}`,
    'inDegrees=no',
    'endheader',
    labels.join('\t'),
  ];
  const row: string[] = [];
  for (let s = 0; s < samples.count; s++) {
    row.length = 0;
    row.push(formatNumber(samples.time[s]!, `time at sample ${s}`));
    model.coordinates.forEach((c, k) => {
      const i = qIndex[k]!;
      const value = i < 0 ? c.defaultValue : samples.values[s * nq + i]!;
      const speed = i < 0 ? 0 : samples.speeds[s * nq + i]!;
      row.push(
        formatNumber(value, `${c.name} at sample ${s}`),
        formatNumber(speed, `${c.name} speed at sample ${s}`),
      );
    });
    model.muscles.forEach((m, k) => {
      const o = s * nm + mIndex[k]!;
      const second =
        fiberState === 'fiber_length' ? samples.fiberLengths[o]! : samples.forces[o]! / m.maxIsometricForce;
      row.push(
        formatNumber(samples.activations[o]!, `${m.name} activation at sample ${s}`),
        formatNumber(second, `${m.name} ${fiberState} at sample ${s}`),
      );
    });
    lines.push(row.join('\t'));
  }
  return `${lines.join('\n')}\n`;
}
