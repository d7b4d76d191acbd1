// Named poses for the Pose folder: target joint angles the pose controller takes the body to.

import type { Feet, PelvisMode } from '../host/protocol.ts';

/** A pose for the pose controller: targets in rad (OpenSim names and signs); the rest held where they start. */
export interface NamedPose {
  readonly id: string;
  readonly label: string;
  readonly note: string;
  /** Where what the pose does standing depends on the feet: the note standing (pelvis free) on each. */
  readonly standingOn?: Readonly<Record<Feet, string>>;
  readonly targets: Readonly<Record<string, number>>;
  /** Standing, the stride it starts from (m, the right foot ahead: SimConfig.stride); absent, side by side. */
  readonly stride?: number;
  /** Standing, the feet it needs (chosen with it: SimConfig.feet); absent, the feet the run has. */
  readonly feet?: Feet;
}

/** The sitting pose standing: without a chair, a squat as deep as the knee extensors can carry. */
const SITTING_STANDING =
  'Both hips flexed 70 deg and both knees 90 deg, standing: with no chair, the knee extensors carry the body in the deepest of squats, at the edge of their strength. The whole-body QP holds it within 2.7 deg with either constants (the COM at 0.77 of its standing height); under Balance "quasi-static stance" the opensim constants hold it and the seed constants\' knees give way after about 7 s, and the panel says when the muscles fall short.';

/** A pose that lifts the right foot, standing on one-axis ankles: why the leg waits, and what it needs. */
function liftOnHinge(what: string, label: string): string {
  return `${what}, standing on the left foot: these feet cannot carry it. The left foot must take the body first, and a one-axis ankle cannot roll the COM over it (no subtalar joint), so the right leg waits and the panel says so. Single-leg stance needs Simulation > Feet "ankle + subtalar" (feet=subtalar in the link), then ${label} again.`;
}

/** The lunge standing: what it is, and why it goes no deeper. */
const LUNGE_STANDING =
  'A split-stance lunge: the run starts with the right foot 0.3 m ahead of the left (Simulation > Stride), then the front knee bends to 32 deg and the back knee to 19 deg, both soles flat on the ground, the COM between them. It goes no deeper: each foot is one rigid body, so the back heel stays down and the back ankle dorsiflexes as far as the back knee bends (24 deg here); a deeper one (0.35 m apart, the front knee at 34 deg, the back ankle at 27) drifted 3 deg off its targets within 20 s. From feet side by side a lunge needs a step, which standing in place cannot make.';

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
    // Measured by `reach --pelvis free --feet subtalar --duration 10` (and --balance stance), seed / opensim: the
    // lift 0.79 / 0.78 s after the target (3.94 / 3.53 s under the stance), the knee within 0.45 / 0.33 deg over
    // the last second (the stance 0.61 / 0.03), no fall.
    standingOn: {
      hinge: liftOnHinge('The right knee bent to 60 deg', 'Knee 60 deg'),
      subtalar:
        'The right knee bent to 60 deg, standing on the left foot (Knee 60 deg stands the body on subtalar feet, Simulation > Feet "ankle + subtalar"): the COM rolls over the left foot and the right foot lifts about 0.8 s after the target is set (3.5-4 s under Balance "quasi-static stance"); the knee within 0.5 deg of it after 10 s.',
    },
    feet: 'subtalar',
    targets: { knee_angle_r: -1.0472 },
  },
  {
    id: 'sitting',
    label: 'Sitting',
    note: 'Both hips flexed 70 deg and both knees 90 deg.',
    // Measured by `reach --pelvis free --duration 10`: the whole-body QP within 2.66 / 2.00 deg over the last
    // second (seed / opensim), the COM at 0.766 of its start height; the stance (--balance stance): opensim within
    // 1.4 deg, the COM at 0.80; seed's left knee falls 38 N m short at 7.2 s (said) and gives way at about 8 s.
    standingOn: {
      hinge: SITTING_STANDING,
      subtalar: SITTING_STANDING,
    },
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
    note: 'The right hip flexed 45 deg and the knee 60 deg (on the bench: a plain target).',
    // Measured by scripts/bench-stance.ts --subtalar true --only mid (README, "Using the app"): set at t = 0, 1, 2,
    // 5 or 10 s of quiet standing, the lift 0.8-0.9 s later under the whole-body QP (3.2-4.5 s under the stance)
    // and the targets held, no fall.
    standingOn: {
      hinge: liftOnHinge('The right hip flexed 45 deg and the knee 60 deg', 'One leg'),
      subtalar:
        'The right hip flexed 45 deg and the knee 60 deg, standing on the left foot (One leg stands the body on subtalar feet, Simulation > Feet "ankle + subtalar"): the COM rolls over the left foot and the right foot lifts about 1 s after the target is set (3.5-4 s under Balance "quasi-static stance"), at the start or during quiet standing (a slider moved during a run lifts the same way).',
    },
    feet: 'subtalar',
    targets: { hip_flexion_r: 0.7854, knee_angle_r: -1.0472 },
  },
  {
    id: 'lunge',
    label: 'Lunge (right foot ahead)',
    note: 'The right hip flexed 28 deg and the knee 32 deg, the left hip at 0 and the knee 19 deg (on the bench: a plain target).',
    // src/model/ragdoll/standing.ts lungePose(splitStance(0.3), front knee -0.55 rad), rounded to 1e-4 rad (a
    // test checks it).
    // Measured by `reach --stride 0.3`, seed / opensim, over the last second of 10 s: the whole-body QP 0.77 / 1.10
    // deg on hinge feet, 1.09 / 1.12 on subtalar feet; the stance 0.22 / 0.27 (0.89 / 0.51 of 20 s) and 4.55 / 0.84
    // (seed's back knee says it at 15 s).
    standingOn: {
      hinge: LUNGE_STANDING,
      subtalar: `${LUNGE_STANDING} On subtalar feet the whole-body QP holds it within 1.2 deg after 10 s; under Balance "quasi-static stance" the split stance turns slowly about the vertical (the subtalars let the feet roll, which lets the pelvis yaw against the hip rotators) and the back knee drifts, 4.6 deg off its target after 10 s with the seed constants (0.8 with opensim's), past 5 deg after 15 s, when the panel says so.`,
    },
    stride: 0.3,
    targets: { hip_flexion_r: 0.486, knee_angle_r: -0.55, hip_flexion_l: 0.0042, knee_angle_l: -0.3345 },
  },
  {
    id: 'kick',
    label: 'Kick',
    note: 'The right hip flexed 45 deg with the knee nearly straight (10 deg).',
    // Measured as Knee 60 deg's: the lift 0.79 / 0.78 s after the target (3.94 / 3.53 s under the stance), the leg
    // within 0.77 / 4.82 deg over the last second of 10 s (opensim 2.25 of 20 s); the stance seed 0.39, opensim
    // fell after the lift.
    standingOn: {
      hinge: liftOnHinge('The right hip flexed 45 deg with the knee nearly straight', 'Kick'),
      subtalar:
        'The right hip flexed 45 deg with the knee nearly straight, standing on the left foot (Kick stands the body on subtalar feet, Simulation > Feet "ankle + subtalar"): the COM rolls over the left foot and the right foot lifts about 0.8 s after the target is set. The whole-body QP holds the leg within 0.8 deg after 10 s with the seed constants, within 5 deg with opensim\'s (2.3 after 20 s); under Balance "quasi-static stance" the seed constants hold it and opensim\'s fall after the lift.',
    },
    feet: 'subtalar',
    targets: { hip_flexion_r: 0.7854, knee_angle_r: -0.1745 },
  },
];

/** How to get feet that can carry the body on one leg, in the panel's and the link's words. */
export const SUBTALAR_HINT =
  'Single-leg stance needs Simulation > Feet "ankle + subtalar" (feet=subtalar in the link).';

/**
 * The stance's notice as the panel shows it: on hinge feet, where it says the feet cannot roll the COM over one
 * foot (stance.ts: "subtalar joints held"), with how to get feet that can.
 */
export function noticeOnFeet(message: string, feet: Feet): string {
  return feet === 'hinge' && message.includes('subtalar joints held')
    ? `${message}. ${SUBTALAR_HINT}`
    : message;
}

/** What the panel says of a named pose on these feet, with the pelvis fixed (the bench) or free (standing). */
export function poseNote(pose: NamedPose, feet: Feet, pelvis: PelvisMode): string {
  return pelvis === 'free' && pose.standingOn ? pose.standingOn[feet] : pose.note;
}

/** The named pose whose targets these are (the same names and values), or null. */
export function namedPoseOf(targets: Readonly<Record<string, number>> | null): NamedPose | null {
  if (targets === null) return null;
  const names = Object.keys(targets);
  return (
    NAMED_POSES.find(
      (p) =>
        Object.keys(p.targets).length === names.length &&
        names.every((n) => Object.hasOwn(p.targets, n) && p.targets[n] === targets[n]),
    ) ?? null
  );
}
