// OpenSim 4.6's RigidTendonMuscle (opensim-core OpenSim/Actuators/RigidTendonMuscle.cpp): its default curves, for
// files that leave them out.
import type { OsimFunction } from '../../schema.ts';
import { SCHUTTE_ACTIVE_CURVE } from '../schutte/params.ts';

/** The default active force-length curve over L_CE / L_opt: Schutte1993Muscle_Deprecated's (RigidTendonMuscle.cpp). */
export const RIGID_TENDON_ACTIVE_CURVE: OsimFunction = SCHUTTE_ACTIVE_CURVE;

/** The default passive force-length curve over L_CE / L_opt (RigidTendonMuscle.cpp constructProperties). */
export const RIGID_TENDON_PASSIVE_CURVE: OsimFunction = Object.freeze({
  type: 'simmSpline',
  x: [-5, 0.998, 0.999, 1, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.601, 1.602, 5],
  y: [0, 0, 0, 0, 0.035, 0.12, 0.26, 0.55, 1.17, 2, 2, 2, 2],
}) as OsimFunction;

/**
 * The default force-velocity curve over the normalized lengthening speed, v / (v_max L_opt)
 * (RigidTendonMuscle.cpp constructProperties).
 */
export const RIGID_TENDON_FORCE_VELOCITY_CURVE: OsimFunction = Object.freeze({
  type: 'simmSpline',
  x: [
    -1.001, -1, -0.95, -0.9, -0.85, -0.8, -0.75, -0.7, -0.65, -0.6, -0.55, -0.5, -0.45, -0.4, -0.35, -0.3,
    -0.25, -0.2, -0.15, -0.1, -0.05, 0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6,
    0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1,
  ],
  y: [
    0, 0, 0.010417, 0.021739, 0.034091, 0.047619, 0.0625, 0.078947, 0.097222, 0.117647, 0.140625, 0.166667,
    0.196429, 0.230769, 0.270833, 0.318182, 0.375, 0.444444, 0.53125, 0.642857, 0.791667, 1, 1.482014,
    1.601571, 1.655791, 1.686739, 1.706751, 1.720753, 1.731099, 1.739055, 1.745365, 1.75049, 1.754736,
    1.758312, 1.761364, 1.763999, 1.766298, 1.768321, 1.770115, 1.771717, 1.773155, 1.774455,
  ],
}) as OsimFunction;
