// The coordinates a simulation of a model starts from, whichever plant runs it: the held ones (locked in the file,
// or held by the caller; a coupler's dependent coordinate cannot be held: its independent one is), the initial
// pose (the defaults, and the values given for independent coordinates), the couplers applied, and the body
// constraints assembled as OpenSim assembles the model before it runs (Model::assemble: loops.ts).
import { applyCouplers, type KinematicTree } from '../kinematics/tree.ts';
import type { AnyModel } from '../schema.ts';
import { assemble, compileLoops } from './loops.ts';

export interface StartingOptions {
  /** Coordinates to hold at their initial values besides those the file locks. */
  readonly hold?: readonly string[];
  /** Initial coordinate values by name (defaults for the rest). */
  readonly initial?: Readonly<Record<string, number>>;
}

/** Per coordinate (tree order): held, and its initial value (assembled onto the loops). */
export function startingCoordinates(
  model: AnyModel,
  tree: KinematicTree,
  options: StartingOptions,
): { held: Uint8Array; initial: Float64Array } {
  const nc = tree.coordinates.length;
  const held = new Uint8Array(nc);
  model.coordinates.forEach((c, i) => {
    if (c.locked) held[i] = 1;
  });
  for (const name of options.hold ?? []) {
    const i = tree.coordinateIndex.get(name);
    if (i === undefined) throw new Error(`hold: unknown coordinate ${name}`);
    held[i] = 1;
  }
  const couplerOf = (c: number) => tree.couplers.find((x) => x.dependent === c)!;
  for (let c = 0; c < nc; c++) {
    if (tree.dependent[c] && held[c]) {
      const by = model.coordinates[c]!.locked ? 'is locked' : 'is held';
      throw new Error(
        `coordinate ${tree.coordinates[c]} ${by} but follows CoordinateCouplerConstraint ${couplerOf(c).name}: ` +
          `hold ${tree.coordinates[couplerOf(c).independent]} instead`,
      );
    }
  }
  const initial = Float64Array.from(tree.defaults);
  for (const [name, value] of Object.entries(options.initial ?? {})) {
    const i = tree.coordinateIndex.get(name);
    if (i === undefined) throw new Error(`initial pose: unknown coordinate ${name}`);
    if (tree.dependent[i]) {
      throw new Error(
        `initial pose: ${name} follows CoordinateCouplerConstraint ${couplerOf(i).name} ` +
          `(give ${tree.coordinates[couplerOf(i).independent]})`,
      );
    }
    initial[i] = value;
  }
  applyCouplers(tree.couplers, initial);
  // OpenSim assembles the model before it runs (Model::assemble): the loops then hold from the start.
  const loops = compileLoops(tree, model.bodyConstraints ?? []);
  if (loops.length > 0) {
    const weight = Float64Array.from(model.coordinates, (c) => (c.freeToSatisfyConstraints ? 0 : 1));
    assemble(
      tree,
      loops,
      initial,
      Uint8Array.from(held, (h) => 1 - h),
      weight,
    );
  }
  return { held, initial };
}
