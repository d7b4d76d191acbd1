// A path point's location in its body's frame and whether it is part of the path, shared by the readable
// API (musclePath, mtuLength, momentArms) and the compiled per-step path update.
import { compileFunction } from '../function/compile.ts';
import type { ScalarFunction } from '../function/scalarFunction.ts';
import type { Coordinate, PathPoint } from '../schema.ts';

// ConditionalPathPoint::isActive in OpenSim 4.6 widens the range by 1e-5 on both sides (inclusive ends).
const CONDITIONAL_RANGE_TOLERANCE = 1e-5; // OpenSim 4.6 ConditionalPathPoint.cpp

/** A coordinate's [min, max] range by name (MovingPathPoint reads its coordinates within their ranges). */
export type CoordinateRange = (name: string) => readonly [number, number];

/** The range resolver of a model's coordinates; throws on a name the model does not have. */
export function coordinateRanges(coordinates: readonly Coordinate[]): CoordinateRange {
  const byName = new Map(coordinates.map((c) => [c.name, c.range]));
  return (name) => {
    const r = byName.get(name);
    if (r === undefined) throw new Error(`path point: unknown coordinate ${name}`);
    return r;
  };
}

/** Point kinds (CompiledPoint.kind, and the compiled paths' flat per-point kinds). */
export const FIXED = 0;
export const CONDITIONAL = 1;
export const MOVING = 2;

/** A path point ready to evaluate; coordinate indices refer to the coordinate order it was compiled for. */
export class CompiledPoint {
  readonly kind: typeof FIXED | typeof CONDITIONAL | typeof MOVING;
  // Location in the body (fixed and conditional points).
  readonly lx: number;
  readonly ly: number;
  readonly lz: number;
  /** Conditional: the coordinate and its inclusive, widened range. */
  readonly coordinate: number;
  readonly lo: number;
  readonly hi: number;
  /** Moving: one function of one coordinate per component. */
  readonly fx: ScalarFunction | null;
  readonly fy: ScalarFunction | null;
  readonly fz: ScalarFunction | null;
  readonly cx: number;
  readonly cy: number;
  readonly cz: number;
  /**
   * Moving: each component's coordinate range (x lo, x hi, y lo, ...). OpenSim 4.6's MovingPathPoint::getLocation
   * evaluates its functions at the coordinate clamped to its range, while getVelocity and getdPointdQ take the
   * coordinate as it is (OpenSim/Simulation/Model/MovingPathPoint.cpp): past its range the point stands still
   * but its rates do not vanish. The location here clamps and the rates do not, as OpenSim's.
   */
  readonly ranges: Float64Array;

  constructor(
    readonly name: string,
    readonly body: string,
    point: PathPoint,
    coordinateIndex: (name: string) => number,
    coordinateRange: CoordinateRange,
  ) {
    this.kind = point.type === 'fixed' ? FIXED : point.type === 'conditional' ? CONDITIONAL : MOVING;
    const location = point.type === 'moving' ? [0, 0, 0] : point.location;
    this.lx = location[0]!;
    this.ly = location[1]!;
    this.lz = location[2]!;
    this.coordinate = point.type === 'conditional' ? coordinateIndex(point.coordinate) : -1;
    this.lo = point.type === 'conditional' ? point.range[0] - CONDITIONAL_RANGE_TOLERANCE : 0;
    this.hi = point.type === 'conditional' ? point.range[1] + CONDITIONAL_RANGE_TOLERANCE : 0;
    const moving = point.type === 'moving' ? point : null;
    this.fx = moving ? compileFunction(moving.x.function) : null;
    this.fy = moving ? compileFunction(moving.y.function) : null;
    this.fz = moving ? compileFunction(moving.z.function) : null;
    this.cx = moving ? coordinateIndex(moving.x.coordinate) : -1;
    this.cy = moving ? coordinateIndex(moving.y.coordinate) : -1;
    this.cz = moving ? coordinateIndex(moving.z.coordinate) : -1;
    this.ranges = new Float64Array(6);
    if (moving) {
      [moving.x, moving.y, moving.z].forEach((axis, i) => {
        const [lo, hi] = coordinateRange(axis.coordinate);
        this.ranges[2 * i] = lo;
        this.ranges[2 * i + 1] = hi;
      });
    }
  }

  static of(
    point: PathPoint,
    coordinateIndex: (name: string) => number,
    coordinateRange: CoordinateRange,
  ): CompiledPoint {
    return new CompiledPoint(point.name, point.body, point, coordinateIndex, coordinateRange);
  }

  /** Whether the point is part of the path now (conditional points only inside their range). */
  isActive(q: ArrayLike<number>): boolean {
    if (this.kind !== CONDITIONAL) return true;
    const v = q[this.coordinate]!;
    return v >= this.lo && v <= this.hi;
  }

  /** Writes the location in the body frame into out[o..o+2]. */
  local(q: ArrayLike<number>, out: Float64Array, o: number): void {
    if (this.kind === MOVING) {
      const r = this.ranges;
      out[o] = this.fx!.value(clamp(q[this.cx]!, r[0]!, r[1]!));
      out[o + 1] = this.fy!.value(clamp(q[this.cy]!, r[2]!, r[3]!));
      out[o + 2] = this.fz!.value(clamp(q[this.cz]!, r[4]!, r[5]!));
    } else {
      out[o] = this.lx;
      out[o + 1] = this.ly;
      out[o + 2] = this.lz;
    }
  }

  /** Writes d(location in the body frame)/d q_c into out[o..o+2]: zero except for moving points. */
  localRate(q: ArrayLike<number>, c: number, out: Float64Array, o: number): void {
    out[o] = this.kind === MOVING && this.cx === c ? this.fx!.derivative(q[c]!) : 0;
    out[o + 1] = this.kind === MOVING && this.cy === c ? this.fy!.derivative(q[c]!) : 0;
    out[o + 2] = this.kind === MOVING && this.cz === c ? this.fz!.derivative(q[c]!) : 0;
  }

  /** Writes the velocity of the point in its body frame for coordinate speeds qdot (moving points only). */
  localVelocity(q: ArrayLike<number>, qdot: ArrayLike<number>, out: Float64Array, o: number): void {
    if (this.kind === MOVING) {
      out[o] = this.fx!.derivative(q[this.cx]!) * qdot[this.cx]!;
      out[o + 1] = this.fy!.derivative(q[this.cy]!) * qdot[this.cy]!;
      out[o + 2] = this.fz!.derivative(q[this.cz]!) * qdot[this.cz]!;
    } else {
      out[o] = 0;
      out[o + 1] = 0;
      out[o + 2] = 0;
    }
  }

  /** Whether the point moves in its body (a moving point). */
  get moves(): boolean {
    return this.kind === MOVING;
  }

  /** Coordinates the point's own location or presence depends on (beyond its body's motion). */
  ownCoordinates(): number[] {
    if (this.kind === CONDITIONAL) return [this.coordinate];
    if (this.kind === MOVING) return [...new Set([this.cx, this.cy, this.cz])];
    return [];
  }
}

/** x within [lo, hi] (SimTK::clamp: NaN stays NaN). */
export function clamp(x: number, lo: number, hi: number): number {
  return Math.min(Math.max(x, lo), hi);
}
