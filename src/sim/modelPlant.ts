// What runs a loaded model, whichever way it is simulated: ModelSimulation (each body a Rapier body, each joint
// an engine joint: description.ts) where the construction can join the model, ReducedSimulation (the model in its
// own coordinates: treeDynamics.ts) where it cannot (a ConstructionError names why) and where body constraints
// close loops (held exactly there, drifting in the engine).
import type { Readout } from '../model/kinematics/layout.ts';
import type { KinematicTree } from '../model/kinematics/tree.ts';
import { ConstructionError } from '../model/multibody/description.ts';
import { SingularMassError } from '../model/multibody/treeDynamics.ts';
import type { AnyModel } from '../model/schema.ts';
import type { ModelGround } from './modelGround.ts';
import { ModelSimulation, type ModelSimulationOptions } from './modelSimulation.ts';
import { ReducedSimulation } from './reducedSimulation.ts';

export interface ModelPlant {
  readonly muscleNames: readonly string[];
  /** The model's CoordinateActuators, then its body actuators, each in its order. */
  readonly actuatorNames: readonly string[];
  /** Every model coordinate, in the model's order. */
  readonly coordinateNames: readonly string[];
  /** The model's bodies in tree order (the model's order). */
  readonly bodyNames: readonly string[];
  /** Per body: its parent's index in bodyNames (-1: ground). */
  readonly bodyParents: readonly number[];
  readonly tree: KinematicTree;
  readonly dt: number;
  /** Per actuator of actuatorNames: its control now. */
  readonly controls: Float64Array;
  /** The ground and the bodies' contact boxes, or null. */
  readonly ground: ModelGround | null;
  readonly time: number;
  readonly steps: number;
  setExcitation(name: string, value: number): void;
  step(n?: number): void;
  coordinates<T extends Readout = Float64Array>(out?: T): T;
  bodyTransforms<T extends Readout = Float64Array>(out?: T): T;
  bodyVelocities<T extends Readout = Float64Array>(out?: T): T;
  lowestContactPoint(): number;
  activations<T extends Readout = Float64Array>(out?: T): T;
  forces<T extends Readout = Float64Array>(out?: T): T;
  fiberLengths<T extends Readout = Float64Array>(out?: T): T;
  free(): void;
}

/**
 * Whether the model's body constraints close loops and nothing asks for the engine (contact forces, the ground's
 * boxes): such a model runs in its own coordinates, its loops held by multipliers. Measured against OpenSim 4.6
 * (tests/opensim/loops.test.ts): the four-bar within 3.5e-6 rad there, 3.39 deg in the engine (its impulse joints
 * drift, and a loop of two degrees of freedom, the five-bar, opens by 6 cm within 20 ms there).
 */
function closesLoops(model: AnyModel, options: ModelSimulationOptions): boolean {
  const contact =
    (model.contactForces?.length ?? 0) +
    (model.smoothContacts?.length ?? 0) +
    (model.elasticForces?.length ?? 0);
  return (model.bodyConstraints?.length ?? 0) > 0 && contact === 0 && !options.ground;
}

/**
 * The model's plant: ModelSimulation, or where the Rapier construction cannot join the model (ConstructionError)
 * ReducedSimulation; where that cannot run it either (contact, the ground), the construction's reason and its.
 */
export async function createModelPlant(
  model: AnyModel,
  options: ModelSimulationOptions = {},
): Promise<ModelPlant> {
  if (closesLoops(model, options)) return new ReducedSimulation(model, options);
  try {
    return await ModelSimulation.create(model, options);
  } catch (e) {
    if (!(e instanceof ConstructionError)) throw e;
    try {
      return new ReducedSimulation(model, options);
    } catch (r) {
      if (r instanceof SingularMassError) throw r;
      throw new Error(
        `${(e as Error).message}; simulated in its own coordinates instead, ${(r as Error).message}`,
      );
    }
  }
}
