// The model's kinematic tree compiled once per Model: joints in parent-before-child order, coordinate
// indices, which bodies lie beyond each joint, and the coordinate couplers (CoordinateCouplerConstraint: a
// dependent coordinate is scaleFactor * f(independent); OpenSim 4.6 CoordinateCouplerConstraint.cpp).
import { compileFunction } from '../function/compile.ts';
import type { ScalarFunction } from '../function/scalarFunction.ts';
import type { AnyModel } from '../schema.ts';
import { type CompiledJoint, compileJoint } from './joint.ts';

export const GROUND = 'ground';

export interface KinematicTree {
  /** Body names; index 0 is ground, then the model's bodies in file order. */
  readonly bodies: readonly string[];
  readonly bodyIndex: ReadonlyMap<string, number>;
  readonly coordinates: readonly string[];
  readonly coordinateIndex: ReadonlyMap<string, number>;
  /** Default value of every coordinate, in `coordinates` order. */
  readonly defaults: Float64Array;
  /** Joints ordered so every joint's parent body is placed before it. */
  readonly joints: readonly CompiledJoint[];
  /** Per body: index into `joints` of the joint that carries it (-1 for ground). */
  readonly jointOfBody: Int32Array;
  /** Per body: index of its parent body (-1 for ground). */
  readonly parentOfBody: Int32Array;
  /** The couplers, each after any that sets its independent coordinate. */
  readonly couplers: readonly CompiledCoupler[];
  /** Per coordinate: whether a coupler sets it. */
  readonly dependent: Uint8Array;
}

/** q[dependent] = scale * f(q[independent]). */
export interface CompiledCoupler {
  readonly name: string;
  readonly independent: number;
  readonly dependent: number;
  readonly scale: number;
  readonly function: ScalarFunction;
}

const cache = new WeakMap<AnyModel, KinematicTree>();

export function kinematicTree(model: AnyModel): KinematicTree {
  let tree = cache.get(model);
  if (!tree) {
    tree = buildTree(model);
    cache.set(model, tree);
  }
  return tree;
}

function buildTree(model: AnyModel): KinematicTree {
  const bodies = [GROUND, ...model.bodies.map((b) => b.name)];
  const bodyIndex = new Map(bodies.map((b, i) => [b, i]));
  if (bodyIndex.size !== bodies.length) throw new Error('duplicate body names (or a body named ground)');
  const coordinates = model.coordinates.map((c) => c.name);
  const coordinateIndex = new Map(coordinates.map((c, i) => [c, i]));
  const indexOf = (name: string) => {
    const i = coordinateIndex.get(name);
    if (i === undefined) throw new Error(`unknown coordinate ${name}`);
    return i;
  };

  const jointOfBody = new Int32Array(bodies.length).fill(-1);
  const parentOfBody = new Int32Array(bodies.length).fill(-1);
  const pending = model.joints.map((j) => compileJoint(j, indexOf));
  const joints: CompiledJoint[] = [];
  const placed = new Set([GROUND]);
  while (pending.length > 0) {
    const next = pending.findIndex((j) => placed.has(j.parent));
    if (next < 0) throw new Error(`joints ${pending.map((j) => j.name).join(', ')} do not hang from ground`);
    const [j] = pending.splice(next, 1) as [CompiledJoint];
    const child = bodyIndex.get(j.child);
    const parent = bodyIndex.get(j.parent);
    if (child === undefined || parent === undefined) throw new Error(`joint ${j.name} names an unknown body`);
    if (placed.has(j.child))
      throw new Error(`body ${j.child} has two joints (closed loops are not supported)`);
    placed.add(j.child);
    jointOfBody[child] = joints.length;
    parentOfBody[child] = parent;
    joints.push(j);
  }
  const loose = bodies.filter((b) => !placed.has(b));
  if (loose.length > 0) throw new Error(`bodies without a joint: ${loose.join(', ')}`);

  const couplers = orderCouplers(
    (model.constraints ?? []).map((c) => ({
      name: c.name,
      independent: indexOf(c.independent),
      dependent: indexOf(c.dependent),
      scale: c.scaleFactor,
      function: compileFunction(c.function),
    })),
  );
  const dependent = new Uint8Array(coordinates.length);
  for (const c of couplers) dependent[c.dependent] = 1;
  const defaults = Float64Array.from(model.coordinates, (c) => c.defaultValue);
  applyCouplers(couplers, defaults);

  return {
    bodies,
    bodyIndex,
    coordinates,
    coordinateIndex,
    defaults,
    joints,
    jointOfBody,
    parentOfBody,
    couplers,
    dependent,
  };
}

/** The couplers ordered so that one whose independent coordinate another sets comes after it. */
function orderCouplers(pending: CompiledCoupler[]): CompiledCoupler[] {
  const out: CompiledCoupler[] = [];
  const waiting = [...pending];
  while (waiting.length > 0) {
    const next = waiting.findIndex((c) => !waiting.some((o) => o !== c && o.dependent === c.independent));
    if (next < 0) throw new Error(`couplers ${waiting.map((c) => c.name).join(', ')} form a loop`);
    out.push(...waiting.splice(next, 1));
  }
  return out;
}

/** Sets every dependent coordinate from its independent one, in coupler order. */
export function applyCouplers(couplers: readonly CompiledCoupler[], q: Float64Array): void {
  for (const c of couplers) q[c.dependent] = c.scale * c.function.value(q[c.independent]!);
}

/**
 * Coordinate values in tree order from a name -> value record; missing names take their default, and
 * dependent coordinates follow their couplers (a value given for one is replaced).
 */
export function coordinateVector(tree: KinematicTree, q: Readonly<Record<string, number>>): Float64Array {
  const out = Float64Array.from(tree.defaults);
  for (const [name, value] of Object.entries(q)) {
    const i = tree.coordinateIndex.get(name);
    if (i === undefined) throw new Error(`unknown coordinate ${name}`);
    out[i] = value;
  }
  applyCouplers(tree.couplers, out);
  return out;
}

/**
 * How every coordinate's speed follows a unit speed of coordinate c under the couplers (OpenSim's
 * MomentArmSolver::computeCouplingVector: the speeds that satisfy the constraints, over c's): 1 at c, the
 * chain rule's product at the coordinates coupled to it, 0 elsewhere.
 */
export function couplingVector(tree: KinematicTree, q: ArrayLike<number>, c: number): Float64Array {
  const out = new Float64Array(tree.coordinates.length);
  out[c] = 1;
  for (const k of tree.couplers) {
    const rate = out[k.independent]!;
    if (rate !== 0)
      out[k.dependent] = out[k.dependent]! + k.scale * k.function.derivative(q[k.independent]!) * rate;
  }
  return out;
}

export function bodyIndexOf(tree: KinematicTree, body: string): number {
  const i = tree.bodyIndex.get(body);
  if (i === undefined) throw new Error(`unknown body ${body}`);
  return i;
}

/** Whether `body` is `ancestor` or lies beyond it (moves with it). */
export function isInSubtree(tree: KinematicTree, ancestor: number, body: number): boolean {
  for (let b = body; b >= 0; b = tree.parentOfBody[b]!) if (b === ancestor) return true;
  return false;
}
