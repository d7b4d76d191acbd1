// The model's kinematic tree compiled once per Model: joints in parent-before-child order, coordinate
// indices, and which bodies lie beyond each joint.
import type { Model } from '../schema.ts';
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
}

const cache = new WeakMap<Model, KinematicTree>();

export function kinematicTree(model: Model): KinematicTree {
  let tree = cache.get(model);
  if (!tree) {
    tree = buildTree(model);
    cache.set(model, tree);
  }
  return tree;
}

function buildTree(model: Model): KinematicTree {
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

  return {
    bodies,
    bodyIndex,
    coordinates,
    coordinateIndex,
    defaults: Float64Array.from(model.coordinates, (c) => c.defaultValue),
    joints,
    jointOfBody,
    parentOfBody,
  };
}

/** Coordinate values in tree order from a name -> value record; missing names take their default. */
export function coordinateVector(tree: KinematicTree, q: Readonly<Record<string, number>>): Float64Array {
  const out = Float64Array.from(tree.defaults);
  for (const [name, value] of Object.entries(q)) {
    const i = tree.coordinateIndex.get(name);
    if (i === undefined) throw new Error(`unknown coordinate ${name}`);
    out[i] = value;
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
