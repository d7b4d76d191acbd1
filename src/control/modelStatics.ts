// Static optimisation of the model itself (gait2392 as OpenSim has it, not the ragdoll) at a held pose, with
// OpenSim 4.6 StaticOptimization's assumptions, for the comparison with its fixture: gravity is the only load,
// speeds are zero, the muscles are the rigid-tendon, no-passive-force ones of muscleForce.ts, each bounded by
// its minimum activation and 1 (OpenSim's bounds are each actuator's min and max control: 0.01 and 1 for every
// gait2392 muscle, recorded in the fixture). Optionally with the fixture's like-for-like additions (passive
// forces, tendon lengths: MuscleOverrides), to check that OpenSim's optimisation with them is what we expect.

import { solveTree } from '../model/kinematics/forward.ts';
import { coordinateMotions, pointRate } from '../model/kinematics/jacobian.ts';
import { coordinateVector, kinematicTree } from '../model/kinematics/tree.ts';
import { transformPoint } from '../model/math/transform.ts';
import { dot, fromTuple } from '../model/math/vec3.ts';
import { muscleParams } from '../model/muscle/params.ts';
import { geometryAt } from '../model/path/geometry.ts';
import type { Preset } from '../model/preset.ts';
import type { Model } from '../model/schema.ts';
import { createLinearForces, rigidTendonForce } from './muscleForce.ts';
import { DEFAULT_RHO, StaticOptimizer } from './staticOptimization.ts';

/**
 * Generalized forces that hold the model at pose q against gravity (N m per coordinate, in `coordinates`
 * order): minus gravity's generalized force, -sum_b m_b g . d(com_b)/dq_j, i.e. what OpenSim's inverse
 * dynamics gives at zero speed and acceleration with no other force.
 */
export function holdTorques(
  model: Model,
  q: Readonly<Record<string, number>>,
  coordinates: readonly string[],
): Float64Array {
  const tree = kinematicTree(model);
  const qv = coordinateVector(tree, q);
  const poses = solveTree(tree, qv);
  const g = fromTuple(model.gravity);
  const coms = model.bodies.map((b) => {
    const index = tree.bodyIndex.get(b.name)!;
    return { index, mass: b.mass, at: transformPoint(poses.bodies[index]!, fromTuple(b.massCenter)) };
  });
  return Float64Array.from(coordinates, (name) => {
    const c = tree.coordinateIndex.get(name);
    if (c === undefined) throw new Error(`unknown coordinate ${name}`);
    const motions = coordinateMotions(tree, poses, qv, c);
    let work = 0;
    for (const b of coms) work += b.mass * dot(g, pointRate(tree, motions, b.index, b.at));
    return -work;
  });
}

export interface ModelStaticOptimization {
  /** Activation per muscle, model order. */
  readonly activations: Float64Array;
  /** OpenSim's fOpt per muscle, N. */
  readonly optimalForces: Float64Array;
  readonly holdTorques: Float64Array;
  readonly sumSquares: number;
  readonly maxResidual: number;
  readonly converged: boolean;
}

/**
 * What scripts/reference/static_optimization.py adds to OpenSim's StaticOptimization for its like-for-like
 * variants, per muscle in model order: a constant passive force along the tendon (N; a PathSpring on the
 * muscle's path there) and the length of the rigid tendon (m; its tendon slack length there).
 */
export interface MuscleOverrides {
  readonly passiveForces?: ArrayLike<number>;
  readonly tendonLengths?: ArrayLike<number>;
}

/** OpenSim 4.6 StaticOptimization at a held pose, by this project's model pieces (see the file header). */
export function modelStaticOptimization(
  model: Model,
  q: Readonly<Record<string, number>>,
  coordinates: readonly string[],
  preset: Preset = 'opensim',
  overrides: MuscleOverrides = {},
): ModelStaticOptimization {
  const n = model.muscles.length;
  const m = coordinates.length;
  const geometry = geometryAt(model, q);
  const forces = createLinearForces(n);
  const so = new StaticOptimizer(n, m);
  model.muscles.forEach((muscle, i) => {
    const p = muscleParams(muscle, preset);
    rigidTendonForce(p, geometry.length(muscle), forces, i, overrides.tendonLengths?.[i]);
    forces.passive[i] = overrides.passiveForces?.[i] ?? 0;
    so.lower[i] = p.minimumActivation;
    const arms = geometry.momentArms(muscle);
    coordinates.forEach((c, j) => {
      so.momentArms[i * m + j] = arms[c] ?? 0;
    });
  });
  const hold = holdTorques(model, q, coordinates);
  so.torques.set(hold);
  so.rho.fill(DEFAULT_RHO);
  const activations = new Float64Array(n);
  const result = so.solve(forces, activations);
  return {
    activations,
    optimalForces: forces.gain,
    holdTorques: hold,
    sumSquares: result.sumSquares,
    maxResidual: result.maxResidual,
    converged: result.converged,
  };
}
