// Public API of the controllers: the pose controller the worker owns, the Plant it drives, and the static
// optimisation with OpenSim's assumptions.

export { DEFAULT_GAINS, type FeedbackGains } from './jointFeedback.ts';
export {
  holdTorques,
  type ModelStaticOptimization,
  type MuscleOverrides,
  modelStaticOptimization,
} from './modelStatics.ts';
export type { Plant } from './plant.ts';
export {
  DEFAULT_CONTROL_INTERVAL,
  DEFAULT_TICK_ITERATIONS,
  PoseController,
  type PoseControllerOptions,
  TargetError,
  type TickReport,
} from './poseController.ts';
