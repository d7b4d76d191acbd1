// Anatomical ranges for the ragdoll joints whose gait2392 range is not anatomical (lumbar: +-90 deg) or that
// gait2392 does not have (neck, shoulders, elbows). Average adult active ranges of motion from the American
// Academy of Orthopaedic Surgeons: Greene WB, Heckman JD (1994) The Clinical Measurement of Joint Motion, AAOS.
// Signs follow the OpenSim coordinates: extension/flexion about +z, bending/adduction about +x (right side),
// rotation about +y.
const deg = Math.PI / 180;

export type Range = readonly [number, number];

/** Thoracolumbar spine (AAOS): flexion 80, extension 25, lateral bending 35, rotation 45 deg. */
export const LUMBAR: Readonly<Record<string, Range>> = {
  lumbar_extension: [-80 * deg, 25 * deg],
  lumbar_bending: [-35 * deg, 35 * deg],
  lumbar_rotation: [-45 * deg, 45 * deg],
};

/** Cervical spine (AAOS): flexion 45, extension 45, lateral bending 45, rotation 60 deg. */
export const NECK: Readonly<Record<string, Range>> = {
  neck_extension: [-45 * deg, 45 * deg],
  neck_bending: [-45 * deg, 45 * deg],
  neck_rotation: [-60 * deg, 60 * deg],
};

/**
 * Shoulder (AAOS): flexion 180, extension 60, abduction 180, internal rotation 70, external rotation 90 deg.
 * AAOS measures no adduction past the anatomical position; the ragdoll lets the arm cross 20 deg in front of
 * the trunk (a chosen value: the trunk does not collide with the arms, and a body lying on its arm presses
 * it there). Flexion stops at 170 deg: the read-back angle wraps at 180 (abduction is cut further, spec.ts
 * MAX_SECOND_ANGLE).
 */
export const SHOULDER: Readonly<Record<'flex' | 'add' | 'rot', Range>> = {
  flex: [-60 * deg, 170 * deg],
  add: [-180 * deg, 20 * deg],
  rot: [-90 * deg, 70 * deg],
};

/** Elbow (AAOS): flexion 150 deg, extension 0. */
export const ELBOW: Range = [0, 150 * deg];
