// What one wrap of a path segment over a wrap object produced (OpenSim 4.6 WrapResult.h): the tangent points
// r1 (nearest the segment's first point) and r2, the length over the surface between them and the surface
// points, all in the wrap object's frame. Preallocated: a path's wrapping reuses its results every step.
import { copy, set, type V3, v3 } from './vec.ts';

/** WrapObject::WrapAction. */
export const NO_WRAP = 0;
export const INSIDE_RADIUS = 1;
export const WRAPPED = 2;
export const MANDATORY_WRAP = 3;
export type WrapAction = typeof NO_WRAP | typeof INSIDE_RADIUS | typeof WRAPPED | typeof MANDATORY_WRAP;

/** Surface points kept per result (the ellipsoid's are at most 500, OpenSim's own bound; more are counted only). */
export const MAX_SURFACE_POINTS = 512;

export class WrapResult {
  /** Indices into the current path of the segment's two points. */
  startPoint = -1;
  endPoint = -1;
  readonly r1: V3 = v3();
  readonly r2: V3 = v3();
  /** Intermediate points of the ellipsoid's wrapping plane. */
  readonly c1: V3 = v3();
  readonly sv: V3 = v3();
  /** The ellipsoid's normalising factor (NaN until an ellipsoid sets it, as in OpenSim). */
  factor = Number.NaN;
  wrapPathLength = 0;
  /** Whether the path has this one wrap only (the cylinder then skips its tangency refinement). */
  singleWrap = false;
  /** Surface points, x y z each; `surfaceCount` of them (only the first MAX_SURFACE_POINTS stored). */
  readonly surface = new Float64Array(MAX_SURFACE_POINTS * 3);
  surfaceCount = 0;
  /**
   * A cylinder wrapped headless keeps only the chord from r1 to the helix's end (OpenSim's two surface points);
   * the helix it measured, for drawing: its turn about the axis (rad, signed) and rise along it (m). NaN
   * otherwise.
   */
  helixTurn = Number.NaN;
  helixRise = Number.NaN;

  clearSurface(): void {
    this.surfaceCount = 0;
  }

  appendSurface(x: number, y: number, z: number): void {
    const k = this.surfaceCount++;
    if (k >= MAX_SURFACE_POINTS) return;
    this.surface[3 * k] = x;
    this.surface[3 * k + 1] = y;
    this.surface[3 * k + 2] = z;
  }

  /** A default-constructed WrapResult: every vector and the length NaN, no surface points. */
  fresh(): void {
    this.startPoint = -1;
    this.endPoint = -1;
    // element by element: TypedArray fill and set cost more than three stores on arrays this short
    set(this.r1, Number.NaN, Number.NaN, Number.NaN);
    set(this.r2, Number.NaN, Number.NaN, Number.NaN);
    set(this.c1, Number.NaN, Number.NaN, Number.NaN);
    set(this.sv, Number.NaN, Number.NaN, Number.NaN);
    this.factor = Number.NaN;
    this.wrapPathLength = Number.NaN;
    this.surfaceCount = 0;
    this.helixTurn = Number.NaN;
    this.helixRise = Number.NaN;
  }

  /**
   * OpenSim's WrapResult assignment, which sets `factor` to NaN: so a wrap object's previous result, which
   * its wrapLine scales by that factor, never carries over into the next wrap (r1 * NaN).
   */
  copyFrom(o: WrapResult): void {
    this.factor = Number.NaN;
    this.singleWrap = o.singleWrap;
    this.startPoint = o.startPoint;
    this.endPoint = o.endPoint;
    copy(this.r1, o.r1);
    copy(this.r2, o.r2);
    copy(this.c1, o.c1);
    copy(this.sv, o.sv);
    this.wrapPathLength = o.wrapPathLength;
    this.helixTurn = o.helixTurn;
    this.helixRise = o.helixRise;
    this.surfaceCount = o.surfaceCount;
    const n = 3 * Math.min(o.surfaceCount, MAX_SURFACE_POINTS);
    for (let i = 0; i < n; i++) this.surface[i] = o.surface[i]!;
  }

  /** PathWrap::resetPreviousWrap. */
  reset(): void {
    this.startPoint = -1;
    this.endPoint = -1;
    this.surfaceCount = 0;
    this.wrapPathLength = 0;
    const inf = Number.NEGATIVE_INFINITY;
    set(this.r1, inf, inf, inf);
    set(this.r2, inf, inf, inf);
    set(this.sv, inf, inf, inf);
  }
}
