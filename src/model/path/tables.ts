// The compiled paths' lookup tables: everything about every muscle's path points that does not change from
// one step to the next, built once from the Model for one body order and one coordinate order, flat (typed
// arrays indexed by source point) so that the per-step passes read them without following object pointers.
// A source point is one entry of a muscle's schema path; muscle m owns source points first[m] ..
// first[m] + capacity[m] - 1, and the same indices are its point slots in the per-step state.
import { FunctionBank } from '../function/functionBank.ts';
import type { AnyModel } from '../schema.ts';
import { CONDITIONAL, CompiledPoint, coordinateRanges, MOVING } from './point.ts';
import { segment } from './segment.ts';
import { type WrapEntry, WrappedPath, type WrappedPathOptions } from './wrap/wrappedPath.ts';

export interface PathTables {
  readonly muscles: readonly string[];
  readonly bodyOrder: readonly string[];
  readonly coordinateOrder: readonly string[];
  readonly nMuscles: number;
  /** Source points (= point slots) in all. */
  readonly nSlots: number;
  /** Per muscle: its first source point and how many it has (its schema path's length). */
  readonly first: Int32Array;
  readonly capacity: Int32Array;
  /** Per source point: FIXED, CONDITIONAL or MOVING (point.ts). */
  readonly kind: Uint8Array;
  /** Per source point: index into bodyOrder of its body (-1: ground, which stays at the origin). */
  readonly body: Int32Array;
  /**
   * Per source point: a conditional point's coordinate and inclusive, widened range (as CompiledPoint.isActive);
   * coordinate -1 for the other points, which are always active.
   */
  readonly conditionCoordinate: Int32Array;
  readonly conditionLo: Float64Array;
  readonly conditionHi: Float64Array;
  /** Per source point (xyz): the location in its body of a point that does not move there (CompiledPoint.local). */
  readonly fixedLocal: Float64Array;
  /**
   * Rest lengths: the segment from an earlier source point p of the same muscle to source point s, when both
   * sit still in one body (fixed or conditional points), has a constant length,
   * restLength[restFirst[s] + (s - 1 - p)]; NaN when they do not, and the lean pass measures the segment.
   * (p need not be s - 1: the conditional points between them may be out of the path.)
   */
  readonly restFirst: Int32Array;
  readonly restLength: Float64Array;
  /**
   * Per source point: whether it can end a segment that is not rigid (one with a moving end, or ends on two
   * bodies), for some set of active conditional points: only such points are placed by the lean pass.
   */
  readonly placeable: Uint8Array;
  /** Per source point: its moving-point index j (-1 if it does not move in its body). */
  readonly movingIndex: Int32Array;
  /** Per moving point j: its source point. */
  readonly movingPoint: Int32Array;
  /** Per moving point j: functions 3j..3j+2 of the bank give x, y, z in its body, of coordinates movingArgument[3j..]. */
  readonly movingFunctions: FunctionBank;
  readonly movingArgument: Int32Array;
  /** Per source point (3 each): the coordinates a moving point follows, each once (-1 padded). */
  readonly movingCoordinates: Int32Array;
  /** Per muscle: whether it wraps (its slots then hold its wrapped path: wrapPass.ts, not the other passes). */
  readonly isWrapped: Uint8Array;
  /** The wrapping muscles, in muscle order. */
  readonly wrapped: readonly WrappedMuscle[];
}

/**
 * A muscle with path wraps: its WrappedPath (bodies numbered bodyOrder index + 1, 0 for ground) and how many path
 * points it has; its capacity holds those and two tangent points per wrap (padded source points, never read).
 */
export interface WrappedMuscle {
  readonly muscle: number;
  readonly points: number;
  readonly path: WrappedPath;
}

/**
 * The tables for bodies and coordinates in the given orders. A body named "ground" may be left out of
 * bodyOrder (it stays at the origin); every other body holding a path point, and every coordinate a
 * conditional or moving point reads, must be listed.
 */
export function pathTables(
  model: AnyModel,
  bodyOrder: readonly string[],
  coordinateOrder: readonly string[],
  wrapOptions: WrappedPathOptions = {},
): PathTables {
  const bodyIndex = new Map(bodyOrder.map((b, i) => [b, i]));
  const coordinateIndex = new Map(coordinateOrder.map((c, i) => [c, i]));
  const coordinateOf = (name: string) => {
    const i = coordinateIndex.get(name);
    if (i === undefined) throw new Error(`compilePaths: coordinate ${name} is not in coordinateOrder`);
    return i;
  };
  const rangeOf = coordinateRanges(model.coordinates);
  const bodyOf = (name: string) => {
    const i = bodyIndex.get(name);
    if (i !== undefined) return i;
    if (name === 'ground') return -1;
    throw new Error(`compilePaths: body ${name} is not in bodyOrder`);
  };

  const nMuscles = model.muscles.length;
  const first = new Int32Array(nMuscles);
  const capacity = new Int32Array(nMuscles);
  const compiled: CompiledPoint[] = [];
  const bodies: number[] = [];
  const wrapped: WrappedMuscle[] = [];
  // Stands for a tangent point's slot in the source arrays: a fixed point on ground that no pass reads.
  const padding = CompiledPoint.of(
    { type: 'fixed', name: 'tangent point', body: 'ground', location: [0, 0, 0] },
    coordinateOf,
    rangeOf,
  );
  model.muscles.forEach((m, k) => {
    first[k] = compiled.length;
    const wraps = m.wraps ?? [];
    capacity[k] = m.path.length + 2 * wraps.length;
    for (const p of m.path) {
      compiled.push(CompiledPoint.of(p, coordinateOf, rangeOf));
      bodies.push(bodyOf(p.body));
    }
    if (wraps.length === 0) return;
    const entries: WrapEntry[] = wraps.map((pathWrap) => {
      const object = model.wrapObjects?.find((o) => o.name === pathWrap.wrapObject);
      if (!object)
        throw new Error(`compilePaths: muscle ${m.name}: unknown wrap object ${pathWrap.wrapObject}`);
      return { pathWrap, object, body: bodyOf(object.body) + 1 };
    });
    const pointBodies = m.path.map((p) => bodyOf(p.body) + 1);
    wrapped.push({
      muscle: k,
      points: m.path.length,
      path: new WrappedPath(entries, pointBodies, wrapOptions),
    });
    for (let i = 0; i < 2 * wraps.length; i++) {
      compiled.push(padding);
      bodies.push(-1);
    }
  });
  const nSlots = compiled.length;
  const body = Int32Array.from(bodies);
  const kind = Uint8Array.from(compiled, (p) => p.kind);
  const fixedLocal = new Float64Array(3 * nSlots);
  const noCoordinates = new Float64Array(coordinateOrder.length);
  compiled.forEach((p, s) => {
    if (!p.moves) p.local(noCoordinates, fixedLocal, 3 * s);
  });

  const restFirst = new Int32Array(nSlots);
  const restLength: number[] = [];
  const local = (s: number, c: number) => fixedLocal[3 * s + c]!;
  for (let m = 0; m < nMuscles; m++) {
    for (let s = first[m]!; s < first[m]! + capacity[m]!; s++) {
      restFirst[s] = restLength.length;
      for (let p = s - 1; p >= first[m]!; p--) {
        const still = kind[s] !== MOVING && kind[p] !== MOVING && body[s] === body[p];
        const rest = segment(local(p, 0), local(p, 1), local(p, 2), local(s, 0), local(s, 1), local(s, 2));
        restLength.push(still ? rest.length : Number.NaN);
      }
    }
  }

  const placeable = new Uint8Array(nSlots);
  for (let m = 0; m < nMuscles; m++) {
    const end = first[m]! + capacity[m]!;
    for (let p = first[m]!; p < end; p++) {
      // The points p may meet next: the following one, and those beyond conditional points that can be out.
      for (let s = p + 1; s < end; s++) {
        if (kind[p] === MOVING || kind[s] === MOVING || body[p] !== body[s]) {
          placeable[p] = 1;
          placeable[s] = 1;
        }
        if (kind[s] !== CONDITIONAL) break;
      }
    }
  }

  // One FunctionBank call a pass evaluates every moving point's three functions.
  const movingPoints = compiled.flatMap((p, s) => (p.moves ? [s] : []));
  const movingIndex = new Int32Array(nSlots).fill(-1);
  movingPoints.forEach((s, j) => {
    movingIndex[s] = j;
  });
  const movingArgument = Int32Array.from(
    movingPoints.flatMap((s) => [compiled[s]!.cx, compiled[s]!.cy, compiled[s]!.cz]),
  );
  const movingFunctions = new FunctionBank(
    movingPoints.flatMap((s) => [compiled[s]!.fx!, compiled[s]!.fy!, compiled[s]!.fz!]),
    Array.from(movingArgument),
    movingPoints.flatMap((s) => Array.from(compiled[s]!.ranges)),
  );
  const movingCoordinates = new Int32Array(3 * nSlots).fill(-1);
  compiled.forEach((p, s) => {
    if (!p.moves) return;
    p.ownCoordinates().forEach((c, i) => {
      movingCoordinates[3 * s + i] = c;
    });
  });

  return {
    muscles: model.muscles.map((m) => m.name),
    bodyOrder: [...bodyOrder],
    coordinateOrder: [...coordinateOrder],
    nMuscles,
    nSlots,
    first,
    capacity,
    kind,
    body,
    conditionCoordinate: Int32Array.from(compiled, (p) => p.coordinate),
    conditionLo: Float64Array.from(compiled, (p) => p.lo),
    conditionHi: Float64Array.from(compiled, (p) => p.hi),
    fixedLocal,
    restFirst,
    restLength: Float64Array.from(restLength),
    placeable,
    movingIndex,
    movingPoint: Int32Array.from(movingPoints),
    movingFunctions,
    movingArgument,
    movingCoordinates,
    isWrapped: Uint8Array.from(model.muscles, (_, k) => (wrapped.some((w) => w.muscle === k) ? 1 : 0)),
    wrapped,
  };
}
