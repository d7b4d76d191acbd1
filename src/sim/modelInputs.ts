// What a loaded model takes from outside, whichever plant runs it (ModelSimulation, ReducedSimulation): its
// muscles' excitations and its actuators' controls, set by name, each held within its bounds, and the
// CoordinateLimitForces on the coordinates left free.
import { type LimitForceSI, limitForceSI } from '../model/force/coordinateLimit.ts';
import type { KinematicTree } from '../model/kinematics/tree.ts';
import type { MuscleSet } from '../model/muscle/muscleSet.ts';
import type { AnyModel } from '../model/schema.ts';

export class ModelInputs {
  /** The model's CoordinateActuators, then its body actuators, each in its order. */
  readonly actuatorNames: readonly string[];
  /** Per actuator of actuatorNames: its control now. */
  readonly controls: Float64Array;
  private readonly bounds: readonly { readonly lo: number; readonly hi: number }[];
  private readonly muscleIndex: ReadonlyMap<string, number>;

  constructor(
    model: AnyModel,
    private readonly muscles: MuscleSet | null,
  ) {
    const all = [...(model.actuators ?? []), ...(model.bodyActuators ?? [])];
    this.actuatorNames = all.map((a) => a.name);
    this.bounds = all.map((a) => ({
      lo: a.minControl ?? Number.NEGATIVE_INFINITY,
      hi: a.maxControl ?? Number.POSITIVE_INFINITY,
    }));
    this.controls = new Float64Array(all.length);
    this.muscleIndex = new Map((muscles?.names ?? []).map((n, i) => [n, i]));
  }

  /** A muscle's excitation (held in [0, 1]) or an actuator's control (held in its bounds), by name. */
  set(name: string, value: number): void {
    if (!Number.isFinite(value)) throw new Error(`excitation must be a finite number, got ${value}`);
    const i = this.muscleIndex.get(name);
    if (i !== undefined) {
      this.muscles!.excitations[i] = Math.min(1, Math.max(0, value));
      return;
    }
    const a = this.actuatorNames.indexOf(name);
    if (a < 0) throw new Error(`unknown muscle or actuator ${name}`);
    const { lo, hi } = this.bounds[a]!;
    this.controls[a] = Math.min(hi, Math.max(lo, value));
  }
}

/** Per CoordinateLimitForce on an unheld coordinate: the coordinate (tree index) and its law in SI units. */
export function limitForcesOf(
  model: AnyModel,
  tree: KinematicTree,
  held: ArrayLike<number>,
): { readonly coordinate: number; readonly law: LimitForceSI }[] {
  return (model.limitForces ?? []).flatMap((f) => {
    const coordinate = tree.coordinateIndex.get(f.coordinate);
    if (coordinate === undefined)
      throw new Error(`CoordinateLimitForce ${f.name}: unknown coordinate ${f.coordinate}`);
    if (held[coordinate]) return [];
    const rotational = model.coordinates[coordinate]!.motionType === 'rotational';
    return [{ coordinate, law: limitForceSI(f, rotational) }];
  });
}
