// Named poses for the Pose folder: target joint angles the pose controller takes the body to.

/** A pose for the pose controller: targets in rad (OpenSim names and signs); the rest held where they start. */
export interface NamedPose {
  readonly id: string;
  readonly label: string;
  readonly note: string;
  readonly targets: Readonly<Record<string, number>>;
}

// Targets of the poses the pose controller was built for. Measured with `npm run -s sim -- reach --target JSON --duration 3
// --pelvis fixed --sample-dt 0.1`, seed and opensim constants: the last second's mean is within 0.04 deg of
// every target, the untargeted leg coordinates within 0.35 deg of their start (kick, opensim; else <= 0.21).
export const NAMED_POSES: readonly NamedPose[] = [
  {
    id: 'stand-straight',
    label: 'Stand straight',
    note: 'No target: the muscles hold every coordinate where it starts (the straight standing pose).',
    targets: {},
  },
  {
    id: 'knee-60',
    label: 'Knee 60 deg',
    note: 'The right knee bent to 60 deg; the rest held straight.',
    targets: { knee_angle_r: -1.0472 },
  },
  {
    id: 'sitting',
    label: 'Sitting',
    note: 'Both hips flexed 70 deg and both knees 90 deg.',
    targets: { hip_flexion_r: 1.2217, knee_angle_r: -1.5708, hip_flexion_l: 1.2217, knee_angle_l: -1.5708 },
  },
  {
    id: 'squat',
    label: 'Squat',
    note: 'Both hips flexed 45 deg, both knees 60 deg; standing (pelvis free), the ankles keep the COM over the feet.',
    targets: { hip_flexion_r: 0.7854, knee_angle_r: -1.0472, hip_flexion_l: 0.7854, knee_angle_l: -1.0472 },
  },
  {
    id: 'one-leg',
    label: 'One leg (right up)',
    note: 'The right hip flexed 45 deg and the knee 60 deg. Standing, the left foot must carry the body first; the ragdoll cannot roll its feet (no subtalar joint), so it says so and the right leg waits.',
    targets: { hip_flexion_r: 0.7854, knee_angle_r: -1.0472 },
  },
  {
    id: 'kick',
    label: 'Kick',
    note: 'The right hip flexed 45 deg with the knee nearly straight (10 deg).',
    targets: { hip_flexion_r: 0.7854, knee_angle_r: -0.1745 },
  },
];
