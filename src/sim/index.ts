// The physics of musclepose: the 13-body ragdoll in Rapier driven by gait2392's muscles. Usable in Node and in
// a Web Worker (no DOM, no three.js).
export { PRESETS, type Preset, presetRules } from '../model/preset.ts';
export type { RagdollBodyName } from '../model/ragdoll/spec.ts';
export { RAGDOLL_BODIES } from '../model/ragdoll/spec.ts';
export {
  DEFAULT_DT,
  DEFAULT_FIBER_INTERVAL,
  DEFAULT_PGS_ITERATIONS,
  DEFAULT_SOLVER_ITERATIONS,
  FREE_SOLVER_ITERATIONS,
  Simulation,
  type SimulationOptions,
  type StepTimings,
} from './simulation.ts';
export type { PelvisMode } from './world.ts';
