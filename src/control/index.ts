// Public API of the pose controller (issue #5): the controller the worker owns, the coordinates and ranges
// the page's target sliders use, and the static optimisation with OpenSim's assumptions.

export { type PoseCoordinate, poseCoordinates } from '../model/ragdoll/poseCoordinates.ts';
export { DEFAULT_GAINS, type FeedbackGains } from './jointFeedback.ts';
export {
  holdTorques,
  type ModelStaticOptimization,
  type MuscleOverrides,
  modelStaticOptimization,
} from './modelStatics.ts';
export {
  DEFAULT_CONTROL_INTERVAL,
  DEFAULT_TICK_ITERATIONS,
  PoseController,
  type PoseControllerOptions,
  TargetError,
  type TickReport,
} from './poseController.ts';
