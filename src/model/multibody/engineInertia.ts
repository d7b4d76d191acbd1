// The principal moments a body is given in the engine. Rapier takes a principal moment of exactly zero as an
// infinite one (the body cannot turn about that axis: measured, a torque impulse on a body of moments 0 leaves
// it at rest, one of 1e-12 kg m^2 turns it), where OpenSim's bodies may be point masses (the double pendulum
// tutorial's rods, inertia 0) or have moments of zero about some axes (leg6dof9musc's toes: 0, 0, 9.0e-4
// kg m^2), which Simbody takes as they are. Each moment is therefore raised to that of a radius of gyration of
// MIN_GYRATION, so such a body turns with the joint that carries it; a moment at or above it is kept. A smaller
// floor leaves a light body too light to turn against its joints in the engine's solver: measured on a point
// mass swung on a hinge (tests/sim/modelSimulation.test.ts), 4.5e-4 rad off its equations of motion over 1 s at
// 1 cm, 7.2e-4 at 1 mm; and on leg6dof9musc with its pelvis free on the ground, while its toes were an engine
// body welded to the calcaneus (they are carried by the talus now: description.ts), the toes turned at
// 77 600 rad/s within 16 ms at 1 mm, 841 at 3 mm, 102 at 5 mm and 216 at 1 cm (at most, over 1 s). No body of the
// fixtures' models has a radius of gyration under 1 cm about any axis but the pendulums', leg6dof9musc's toes
// and Rajagopal 2015's patellae (7 mm; carried by the femurs).

import type { Vec3 } from '../math/vec3.ts';

/** m: the smallest radius of gyration the engine is given about any principal axis. */
export const MIN_GYRATION = 1e-2;

/** The principal moments (kg m^2) of a body of `mass` (kg) as the engine gets them. */
export function engineMoments(mass: number, moments: Vec3): Vec3 {
  const floor = mass * MIN_GYRATION * MIN_GYRATION;
  return { x: Math.max(moments.x, floor), y: Math.max(moments.y, floor), z: Math.max(moments.z, floor) };
}

/**
 * The mass a moving body of no mass is given in the engine, as a share of the mass of the engine bodies below it
 * (description.ts floorMasses): Rapier's dynamic bodies need a mass, Simbody's need not where their children
 * carry it. Measured against OpenSim 4.6 (tests/opensim/massless.test.ts, worst coordinate over 2 s, at 16
 * solver substeps: modelSimulation.ts MODEL_FLOOR_SOLVER_ITERATIONS): a pendulum on a massless cart 0.245 rad at
 * 1e-2 (the floor's own inertia), 0.038 at 1e-3, 0.041 at 3e-4 (the solver's; 0.022 at 32 substeps); a rod on a
 * massless gimbal of two pins 2.1e-4, 3.5e-4, 1.1e-3 rad. WalkerModel, its massless body between two sliders and
 * contacts, runs through its fall only at 1e-1 (at 1e-2 and 1e-3 its impact on the platform diverges at 0.70 s).
 */
export const MASS_FLOOR = 1e-3;
