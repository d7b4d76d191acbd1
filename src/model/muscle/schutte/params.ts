// OpenSim 4.6's Schutte1993Muscle_Deprecated (opensim-core OpenSim/Actuators/Schutte1993Muscle_Deprecated.cpp):
// its property defaults, for files that leave them out, and the constants its algorithm writes in.
import type { OsimFunction } from '../../schema.ts';

/** Schutte1993Muscle_Deprecated::constructProperties. */
export const SCHUTTE_DEFAULTS = Object.freeze({
  /** time_scale, s: the model's equations run in time normalized by it (Schutte1993Muscle_Deprecated.cpp). */
  timeScale: 0.1,
  /** activation1: the rise's excitation-dependent rate (Schutte1993Muscle_Deprecated.cpp). */
  activation1: 7.667,
  /** activation2: the rise's and fall's constant rate (Schutte1993Muscle_Deprecated.cpp). */
  activation2: 1.459854,
  /** damping, in normalized force per normalized fiber velocity (Schutte1993Muscle_Deprecated.cpp). */
  damping: 0.1,
});

/** The default tendon force-length curve: normalized force over tendon strain (Schutte1993Muscle_Deprecated.cpp). */
export const SCHUTTE_TENDON_CURVE: OsimFunction = Object.freeze({
  type: 'simmSpline',
  x: [
    -10, -0.002, -0.001, 0, 0.00131, 0.00281, 0.00431, 0.00581, 0.00731, 0.00881, 0.0103, 0.0118, 0.0123, 9.2,
    9.201, 9.202, 20,
  ],
  y: [0, 0, 0, 0, 0.0108, 0.0257, 0.0435, 0.0652, 0.0915, 0.123, 0.161, 0.208, 0.227, 345, 345, 345, 345],
}) as OsimFunction;

/** The default active force-length curve over L_CE / L_opt (Schutte1993Muscle_Deprecated.cpp). */
export const SCHUTTE_ACTIVE_CURVE: OsimFunction = Object.freeze({
  type: 'simmSpline',
  x: [
    -5.307692, -4.307692, -1.923077, -0.884615, -0.269231, 0.230769, 0.461538, 0.52725, 0.62875, 0.71875,
    0.86125, 1.045, 1.2175, 1.43875, 1.5, 1.615385, 2, 2.961538, 3.692308, 5.461538, 9.901902,
  ],
  y: [
    0.012188, 0.021899, 0.036466, 0.052493, 0.075312, 0.114158, 0.157859, 0.226667, 0.636667, 0.856667, 0.95,
    0.993333, 0.77, 0.246667, 0.193821, 0.133252, 0.072683, 0.044417, 0.036341, 0.021899, 0.007332,
  ],
}) as OsimFunction;

/**
 * Constants calcFiberVelocity writes in (Schutte1993Muscle_Deprecated.cpp, after Schutte 1993 as Raasch and
 * Schutte derived them): kv, the concentric curvature; slope_k, the eccentric slope; fmax, the eccentric
 * force limit over a f_L.
 */
export const SCHUTTE_KV = 0.15;
export const SCHUTTE_SLOPE_K = 0.13;
export const SCHUTTE_FMAX = 1.4;

/**
 * calcNonzeroPassiveForce's exponential, used where the file leaves passive_force_length_curve at its default:
 * exp(8 (L_CE / L_opt - 1)) / exp(4), 1 at 1.5 L_opt (Schutte1993Muscle_Deprecated.cpp).
 */
export const SCHUTTE_PASSIVE_EXPONENT = 8;
export const SCHUTTE_PASSIVE_OFFSET = 4;

/**
 * computeIsometricForce's iteration: at most 100 steps, stopping once tendon and fiber forces agree within
 * 0.01 N; its tendon stiffness floor from a modulus of 1200 over a maximum stress of 32
 * (Schutte1993Muscle_Deprecated.cpp).
 */
export const SCHUTTE_EQUILIBRIUM = Object.freeze({
  maxIterations: 100,
  errorLimit: 0.01,
  tendonElasticModulus: 1200,
  tendonMaxStress: 32,
});
