// Flat per-body array layouts shared with the physics engine (all quantities in ground).

/** Floats per body in a pose array: position px, py, pz, then the unit quaternion qx, qy, qz, qw. */
export const POSE_STRIDE = 7;
/** Floats per body in a velocity array: velocity of the body frame's origin vx, vy, vz, then ω. */
export const VELOCITY_STRIDE = 6;
/** Floats per body in a wrench array: force fx, fy, fz, then the torque about the body frame's origin. */
export const WRENCH_STRIDE = 6;

/** The precisions a flat-array reader fills: the caller chooses (Float32 rounds each value to nearest). */
export type Readout = Float64Array | Float32Array;
