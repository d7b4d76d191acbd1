// A muscle path wrapped over its wrap objects as OpenSim 4.6 wraps it (opensim-core
// OpenSim/Simulation/Model/GeometryPath.cpp applyWrapObjects, calcPathLengthChange,
// calcLengthAfterPathComputation, produceForces; OpenSim/Simulation/Wrap/WrapObject.cpp wrapPathSegment).
// Own code after OpenSim's steps:
// - the path's wraps are tried in their order; each removes its own tangent points from the current path,
//   then tries every segment of its range (1-based point indices, -1 = first / last; inactive conditional
//   points skipped): the first segment the wrap must take (mandatory) wins, otherwise the one whose length
//   grows least; its two tangent points enter the path after the segment's first point;
// - with two or more wraps the whole pass repeats, up to 8 times, until the length changes by less than
//   0.5 mm (so the length is that of the last pass, not of a converged path), and when the first wrap did
//   not wrap and the second had a point inside, the first two swap once;
// - the length sums the straight segments and, between a wrap's two tangent points, its surface length;
// - with one tension, each point (tangent points too, on the wrap object's body) takes the unit vectors
//   of its segments to points on other bodies, as produceForces applies them.
// Points arrive in ground; each wrap object's frame is its body's pose times its own translation and
// body-fixed XYZ rotation. Nothing is allocated per call.
import { cos, sin } from '../../math/libm.ts';
import { fromBodyFixedXYZ } from '../../math/mat3.ts';
import { CylinderWarmStart, wrapCylinder } from './cylinder.ts';
import { AXIAL, HYBRID, MIDPOINT, wrapEllipsoid } from './ellipsoid.ts';
import {
  INSIDE_RADIUS,
  MANDATORY_WRAP,
  MAX_SURFACE_POINTS,
  NO_WRAP,
  WRAPPED,
  type WrapAction,
  WrapResult,
} from './result.ts';
import { wrapSphere } from './sphere.ts';
import { wrapTorus } from './torus.ts';
import { type PathWrap, quadrantAxis, type WrapObject } from './types.ts';
import { copy, cross, type V3, v3 } from './vec.ts';

/** One wrap of a path: the PathWrap entry, its wrap object and the index of that object's body. */
export interface WrapEntry {
  pathWrap: PathWrap;
  object: WrapObject;
  body: number;
}

/** SimTK::Eps: calcSpeedBetween's test for coincident points. */
const EPS = 2.220446049250313e-16;
/** SimTK::SignificantReal (Eps^(7/8)), produceForces' test for coincident points. */
const SIGNIFICANT_REAL = 2.009718347115232e-14;
/** GeometryPath::applyWrapObjects: at most 8 passes with two or more wraps, until the length moves < 0.5 mm. */
const MAX_PASSES = 8;
const PASS_TOLERANCE = 0.0005;

/** Spacing of the drawn helix of a cylinder wrapped headless (OpenSim's own surface points are 2 mm apart). */
const HELIX_STEP = 0.002;
/** Wrap results remembered per wrap object within one compute (the passes often repeat a segment exactly). */
const MEMO = 4;

const KIND_CYLINDER = 0;
const KIND_SPHERE = 1;
const KIND_ELLIPSOID = 2;
const KIND_TORUS = 3;

class CompiledWrap {
  readonly kind: number;
  readonly active: boolean;
  readonly body: number;
  /** Index among the path's distinct wrap objects (two entries may share one). */
  readonly objectId: number;
  readonly method: number;
  readonly rangeStart: number;
  readonly rangeEnd: number;
  readonly radius: number;
  readonly length: number;
  readonly innerRadius: number;
  readonly outerRadius: number;
  readonly dimensions: V3 = v3();
  readonly wrapAxis: number;
  readonly wrapSign: number;
  /** The wrap frame in its body: rotation (row-major) and origin. */
  readonly rbw = new Float64Array(9);
  readonly tbw = v3();
  /** The wrap frame in ground this step. */
  readonly rgw = new Float64Array(9);
  readonly pgw = v3();
  /**
   * The best wrap this pass and the previous one OpenSim keeps (its c1, sv carry over; see WrapResult), kept for
   * an ellipsoid only, the one kind whose wrapLine reads it.
   */
  readonly best = new WrapResult();
  readonly previous = new WrapResult();
  /** Whether its tangent points are in the current path; where they are in ground and the surface length. */
  inPath = false;
  readonly r1g = v3();
  readonly r2g = v3();
  wrapLength = 0;
  /**
   * The tangent points' ground positions as OpenSim's Point::getLocationInGround returns them: cached the first
   * time they are asked for at a pose (Stage::Position) and not refreshed when a later pass moves the points.
   */
  readonly r1c = v3();
  readonly r2c = v3();
  r1Cached = false;
  r2Cached = false;
  /**
   * This compute's last wrapLine calls: their segment ends in the wrap frame, the previous result's version
   * they saw (the ellipsoid reads its c1 and sv), the action and the result. wrapLine is a function of these,
   * so an exact repeat takes the remembered answer, the same doubles.
   */
  readonly memoIn = new Float64Array(6 * MEMO);
  readonly memoVersion = new Int32Array(MEMO);
  readonly memoAction = new Int32Array(MEMO);
  readonly memoOut: readonly WrapResult[] = Array.from({ length: MEMO }, () => new WrapResult());
  memoCount = 0;
  memoNext = 0;
  /** Counts changes of `previous`. */
  previousVersion = 0;
  /** A cylinder's warm-started refinement (WrappedPathOptions.warmStart), or null. */
  readonly warm: CylinderWarmStart | null;

  constructor(entry: WrapEntry, objectId: number, warmStart: boolean) {
    const o = entry.object;
    this.kind =
      o.kind === 'cylinder'
        ? KIND_CYLINDER
        : o.kind === 'sphere'
          ? KIND_SPHERE
          : o.kind === 'ellipsoid'
            ? KIND_ELLIPSOID
            : KIND_TORUS;
    this.active = o.active;
    this.body = entry.body;
    this.objectId = objectId;
    const method = entry.pathWrap.method;
    this.method = method === 'hybrid' ? HYBRID : method === 'midpoint' ? MIDPOINT : AXIAL;
    this.rangeStart = entry.pathWrap.range[0];
    this.rangeEnd = entry.pathWrap.range[1];
    this.radius = o.kind === 'cylinder' || o.kind === 'sphere' ? o.radius : 0;
    this.length = o.kind === 'cylinder' ? o.length : 0;
    this.innerRadius = o.kind === 'torus' ? o.innerRadius : 0;
    this.outerRadius = o.kind === 'torus' ? o.outerRadius : 0;
    if (o.kind === 'ellipsoid') this.dimensions.set(o.dimensions);
    const q = quadrantAxis(o.quadrant);
    // OpenSim leaves _wrapAxis at 0 for "all" (its sign 0 marks it unconstrained)
    this.wrapAxis = Math.max(q.axis, 0);
    this.wrapSign = q.sign;
    this.rbw.set(fromBodyFixedXYZ(o.xyzBodyRotation[0], o.xyzBodyRotation[1], o.xyzBodyRotation[2]));
    this.tbw.set(o.translation);
    this.previous.reset();
    this.warm = warmStart && o.kind === 'cylinder' ? new CylinderWarmStart() : null;
  }

  setPrevious(wr: WrapResult | null): void {
    // only the ellipsoid reads its previous result (its c1 and sv): the others' copy would go unread
    if (this.kind === KIND_ELLIPSOID) {
      if (wr === null) this.previous.reset();
      else this.previous.copyFrom(wr);
    }
    this.previousVersion++;
  }

  /** The remembered result of wrapLine for these segment ends, copied into `wr`; -1 if none. */
  recall(la: V3, lb: V3, wr: WrapResult): number {
    const m = this.memoIn;
    for (let k = 0; k < this.memoCount; k++) {
      const o = 6 * k;
      if (
        m[o] === la[0] &&
        m[o + 1] === la[1] &&
        m[o + 2] === la[2] &&
        m[o + 3] === lb[0] &&
        m[o + 4] === lb[1] &&
        m[o + 5] === lb[2] &&
        this.memoVersion[k] === this.previousVersion
      ) {
        const start = wr.startPoint;
        const end = wr.endPoint;
        wr.copyFrom(this.memoOut[k]!);
        wr.startPoint = start;
        wr.endPoint = end;
        return this.memoAction[k]!;
      }
    }
    return -1;
  }

  remember(la: V3, lb: V3, action: WrapAction, wr: WrapResult): void {
    const k = this.memoNext;
    this.memoNext = (k + 1) % MEMO;
    if (this.memoCount < MEMO) this.memoCount++;
    const m = this.memoIn;
    const o = 6 * k;
    m[o] = la[0]!;
    m[o + 1] = la[1]!;
    m[o + 2] = la[2]!;
    m[o + 3] = lb[0]!;
    m[o + 4] = lb[1]!;
    m[o + 5] = lb[2]!;
    this.memoVersion[k] = this.previousVersion;
    this.memoAction[k] = action;
    this.memoOut[k]!.copyFrom(wr);
  }

  /** The wrap frame in ground from its body's pose (rotation row-major at pose[o..o+8], origin at o+9..o+11). */
  place(pose: ArrayLike<number>, o: number): void {
    // the loops over i and j written out on scalars: the same products and sums in the same order
    const r = this.rgw;
    const b = this.rbw;
    const t = this.tbw;
    const b0 = b[0]!;
    const b1 = b[1]!;
    const b2 = b[2]!;
    const b3 = b[3]!;
    const b4 = b[4]!;
    const b5 = b[5]!;
    const b6 = b[6]!;
    const b7 = b[7]!;
    const b8 = b[8]!;
    const t0 = t[0]!;
    const t1 = t[1]!;
    const t2 = t[2]!;
    const p = this.pgw;
    for (let i = 0; i < 3; i++) {
      const a0 = pose[o + 3 * i]!;
      const a1 = pose[o + 3 * i + 1]!;
      const a2 = pose[o + 3 * i + 2]!;
      r[3 * i] = a0 * b0 + a1 * b3 + a2 * b6;
      r[3 * i + 1] = a0 * b1 + a1 * b4 + a2 * b7;
      r[3 * i + 2] = a0 * b2 + a1 * b5 + a2 * b8;
      p[i] = pose[o + 9 + i]! + a0 * t0 + a1 * t1 + a2 * t2;
    }
  }

  /** Ground point g into the wrap frame. */
  toLocal(g: V3, out: V3): void {
    const x = g[0]! - this.pgw[0]!;
    const y = g[1]! - this.pgw[1]!;
    const z = g[2]! - this.pgw[2]!;
    const r = this.rgw;
    out[0] = r[0]! * x + r[3]! * y + r[6]! * z;
    out[1] = r[1]! * x + r[4]! * y + r[7]! * z;
    out[2] = r[2]! * x + r[5]! * y + r[8]! * z;
  }

  /** A wrap-frame point into ground. */
  toGround(l: V3, out: V3): void {
    const r = this.rgw;
    const x = l[0]!;
    const y = l[1]!;
    const z = l[2]!;
    out[0] = this.pgw[0]! + r[0]! * x + r[1]! * y + r[2]! * z;
    out[1] = this.pgw[1]! + r[3]! * x + r[4]! * y + r[5]! * z;
    out[2] = this.pgw[2]! + r[6]! * x + r[7]! * y + r[8]! * z;
  }
}

const pa = v3();
const pb = v3();
const la = v3();
const lb = v3();
const ga = v3();
const gb = v3();

export interface WrappedPathOptions {
  /**
   * Start each cylinder's tangency refinement (paths of several wraps) where it ended for the same segment in the
   * same pass at the last compute, instead of at OpenSim's estimate: far fewer refinement steps along a
   * trajectory, and tangent points within the same 0.1 deg of tangency but not OpenSim's doubles (cylinder.ts
   * CylinderWarmStart). Off by default.
   */
  readonly warmStart?: boolean;
}

export class WrappedPath {
  readonly wraps: readonly CompiledWrap[];
  readonly pointCount: number;
  private readonly pointBodies: Int32Array;
  /** The current path: point indices (>= 0) and tangent points (-(2w + 1): wrap w's first, -(2w + 2) its second). */
  readonly current: Int32Array;
  currentLength = 0;
  /** The path's length after the last compute. */
  length = 0;
  /** The last wrap pass's length while nothing has changed the path since (NaN otherwise). */
  private passLength = Number.NaN;
  /** The wrap pass under way (applyWrapObjects), for the warm start's keys. */
  private pass = 0;
  private readonly order: Int32Array;
  private readonly results: Int32Array;
  private readonly wr = new WrapResult();
  private points: Float64Array = new Float64Array(0);
  private bodyPoses: ArrayLike<number> = new Float64Array(0);
  /** Unit-tension forces from `forces()`: their count, entries of `current`, bodies, points and vectors in ground. */
  forceCount = 0;
  readonly forceEntry: Int32Array;
  readonly forceBody: Int32Array;
  readonly forcePoint: Float64Array;
  readonly forceVector: Float64Array;

  constructor(
    entries: readonly WrapEntry[],
    pointBodies: readonly number[],
    options: WrappedPathOptions = {},
  ) {
    const names: string[] = [];
    this.wraps = entries.map((e) => {
      let id = names.indexOf(e.object.name);
      if (id < 0) id = names.push(e.object.name) - 1;
      // a single wrap skips the refinement (result.singleWrap), so it has nothing to start warm
      return new CompiledWrap(e, id, options.warmStart === true && entries.length > 1);
    });
    this.pointCount = pointBodies.length;
    this.pointBodies = Int32Array.from(pointBodies);
    const capacity = this.pointCount + 2 * this.wraps.length;
    this.current = new Int32Array(capacity);
    this.order = new Int32Array(this.wraps.length);
    this.results = new Int32Array(this.wraps.length);
    this.forceEntry = new Int32Array(capacity);
    this.forceBody = new Int32Array(capacity);
    this.forcePoint = new Float64Array(3 * capacity);
    this.forceVector = new Float64Array(3 * capacity);
  }

  /**
   * Wraps the path. `points`: every path point in ground (3 per point, inactive ones too); `active`: which
   * points are in the path (null: all); `bodyPoses`: 12 numbers per body index (rotation row-major, origin),
   * read for the wrap objects' bodies. Returns the length (m).
   */
  compute(points: Float64Array, active: ArrayLike<boolean> | null, bodyPoses: ArrayLike<number>): number {
    this.points = points;
    this.bodyPoses = bodyPoses;
    let n = 0;
    for (let i = 0; i < this.pointCount; i++) if (this.isActive(active, i)) this.current[n++] = i;
    this.currentLength = n;
    for (const w of this.wraps) {
      w.inPath = false;
      w.r1Cached = false;
      w.r2Cached = false;
      w.memoCount = 0;
      w.warm?.turn();
      w.place(bodyPoses, 12 * w.body);
    }
    this.passLength = Number.NaN;
    if (this.wraps.length > 0 && n > 0) this.applyWrapObjects(active);
    // the last pass's length is calcLength's now (nothing moved since; its cached tangent points are read)
    this.length = n > 0 ? (Number.isNaN(this.passLength) ? this.calcLength() : this.passLength) : 0;
    return this.length;
  }

  /** Where an entry of `current` is in ground (a tangent point: where the last pass put it). */
  entryLocation(e: number, out: V3): V3 {
    if (e >= 0) {
      out[0] = this.points[3 * e]!;
      out[1] = this.points[3 * e + 1]!;
      out[2] = this.points[3 * e + 2]!;
    } else {
      const k = -e - 1;
      copy(out, (k & 1) === 0 ? this.wraps[k >> 1]!.r1g : this.wraps[k >> 1]!.r2g);
    }
    return out;
  }

  /**
   * An entry's ground position as OpenSim's lengths, length changes and force directions read it
   * (Point::getLocationInGround): a tangent point's is cached the first time it is read at this pose, so
   * after a later pass moves the point it is still where it was then.
   */
  entryPosition(e: number, out: V3): V3 {
    if (e >= 0) return this.entryLocation(e, out);
    const k = -e - 1;
    const w = this.wraps[k >> 1]!;
    if ((k & 1) === 0) {
      if (!w.r1Cached) {
        copy(w.r1c, w.r1g);
        w.r1Cached = true;
      }
      copy(out, w.r1c);
    } else {
      if (!w.r2Cached) {
        copy(w.r2c, w.r2g);
        w.r2Cached = true;
      }
      copy(out, w.r2c);
    }
    return out;
  }

  /**
   * Wrap w's path over its surface, for drawing: points in ground into out (3 each, at most out.length / 3),
   * from r1 to r2; their count (0 when w does not wrap now). OpenSim's surface points, but for a cylinder
   * wrapped headless, whose two points are a chord, the helix it measured, and for a sphere, whose interior
   * points OpenSim turns by the angle taken as degrees, the arc it measured: a point every 2 mm.
   */
  surfacePoints(w: number, out: Float64Array): number {
    const ws = this.wraps[w]!;
    if (!ws.inPath) return 0;
    const best = ws.best;
    const max = Math.floor(out.length / 3);
    if (Number.isFinite(best.helixTurn)) {
      let n = Math.ceil(best.wrapPathLength / HELIX_STEP) + 1;
      if (n < 2) n = 2;
      if (n > max) n = max;
      const x = best.r1[0]!;
      const y = best.r1[1]!;
      for (let k = 0; k < n; k++) {
        const t = k / (n - 1);
        const c = cos(t * best.helixTurn);
        const s = sin(t * best.helixTurn);
        la[0] = c * x - s * y;
        la[1] = s * x + c * y;
        la[2] = best.r1[2]! + t * best.helixRise;
        ws.toGround(la, ga);
        out[3 * k] = ga[0]!;
        out[3 * k + 1] = ga[1]!;
        out[3 * k + 2] = ga[2]!;
      }
      return n;
    }
    if (ws.kind === KIND_SPHERE) return this.sphereArc(ws, out, max);
    const n = Math.min(best.surfaceCount, MAX_SURFACE_POINTS, max);
    for (let k = 0; k < n; k++) {
      la[0] = best.surface[3 * k]!;
      la[1] = best.surface[3 * k + 1]!;
      la[2] = best.surface[3 * k + 2]!;
      ws.toGround(la, ga);
      out[3 * k] = ga[0]!;
      out[3 * k + 1] = ga[1]!;
      out[3 * k + 2] = ga[2]!;
    }
    return n;
  }

  /** The great-circle arc of a sphere's wrap, r1 turned about r1 x r2 by the arc's signed angle (length / r). */
  private sphereArc(ws: CompiledWrap, out: Float64Array, max: number): number {
    const best = ws.best;
    const angle = best.wrapPathLength / ws.radius;
    cross(axis, best.r1, best.r2);
    const an = Math.sqrt(axis[0]! * axis[0]! + axis[1]! * axis[1]! + axis[2]! * axis[2]!);
    let n = Math.ceil(Math.abs(best.wrapPathLength) / HELIX_STEP) + 1;
    if (n < 2 || !(an > 0)) n = 2;
    if (n > max) n = max;
    const kx = axis[0]! / an;
    const ky = axis[1]! / an;
    const kz = axis[2]! / an;
    const x = best.r1[0]!;
    const y = best.r1[1]!;
    const z = best.r1[2]!;
    const kdot = kx * x + ky * y + kz * z;
    for (let k = 0; k < n; k++) {
      if (k === n - 1 || !(an > 0)) la.set(k === 0 ? best.r1 : best.r2);
      else {
        const a = (angle * k) / (n - 1);
        const c = cos(a);
        const sn = sin(a);
        la[0] = x * c + (ky * z - kz * y) * sn + kx * kdot * (1 - c);
        la[1] = y * c + (kz * x - kx * z) * sn + ky * kdot * (1 - c);
        la[2] = z * c + (kx * y - ky * x) * sn + kz * kdot * (1 - c);
      }
      ws.toGround(la, ga);
      out[3 * k] = ga[0]!;
      out[3 * k + 1] = ga[1]!;
      out[3 * k + 2] = ga[2]!;
    }
    return n;
  }

  /** The body an entry of `current` moves with (a tangent point: its wrap object's body). */
  entryBody(e: number): number {
    return e >= 0 ? this.pointBodies[e]! : this.wraps[(-e - 1) >> 1]!.body;
  }

  private entryObject(e: number): number {
    return e >= 0 ? -1 : this.wraps[(-e - 1) >> 1]!.objectId;
  }

  private isActive(active: ArrayLike<boolean> | null, i: number): boolean {
    return active === null || active[i] === true;
  }

  private removeWrapPoints(w: number): void {
    const first = -(2 * w + 1);
    const c = this.current;
    for (let j = 0; j < this.currentLength; j++)
      if (c[j] === first) {
        for (let k = j; k + 2 < this.currentLength; k++) c[k] = c[k + 2]!;
        this.currentLength -= 2;
        this.wraps[w]!.inPath = false;
        return;
      }
  }

  private insertWrapPoints(w: number, at: number): void {
    const c = this.current;
    for (let k = this.currentLength - 1; k >= at; k--) c[k + 2] = c[k]!;
    c[at] = -(2 * w + 1);
    c[at + 1] = -(2 * w + 2);
    this.currentLength += 2;
  }

  private applyWrapObjects(active: ArrayLike<boolean> | null): void {
    const count = this.wraps.length;
    const order = this.order;
    const results = this.results;
    for (let i = 0; i < count; i++) order[i] = i;
    const maxPasses = count < 2 ? 1 : MAX_PASSES;
    let lastLength = Number.POSITIVE_INFINITY;
    const wr = this.wr;
    for (let kk = 0; kk < maxPasses; kk++) {
      this.pass = kk;
      this.passLength = Number.NaN;
      for (let i = 0; i < count; i++) {
        results[i] = NO_WRAP;
        const wi = order[i]!;
        const ws = this.wraps[wi]!;
        const best = ws.best;
        best.clearSurface();
        let minLengthChange = Number.POSITIVE_INFINITY;
        this.removeWrapPoints(wi);
        if (!ws.active) continue;

        const last = this.pointCount - 1;
        const wrapStart = ws.rangeStart < 1 ? 0 : ws.rangeStart - 1;
        const wrapEnd = ws.rangeEnd < 1 ? last : ws.rangeEnd - 1;
        let jfwd = wrapStart;
        for (; jfwd <= wrapEnd; jfwd++) if (this.isActive(active, jfwd)) break;
        if (jfwd > wrapEnd) return;
        let jrev = wrapEnd;
        for (; jrev >= wrapStart; jrev--) if (this.isActive(active, jrev)) break;
        if (jrev < wrapStart) return;
        let start = -1;
        let end = -1;
        for (let j = 0; j < this.currentLength; j++) {
          if (this.current[j] === jfwd) start = j;
          if (this.current[j] === jrev) end = j;
        }
        if (start === -1 || end === -1) return;

        for (let pt1 = start; pt1 < end; pt1++) {
          const pt2 = pt1 + 1;
          const o1 = this.entryObject(this.current[pt1]!);
          const o2 = this.entryObject(this.current[pt2]!);
          if (o1 >= 0 && o2 >= 0 && o1 === o2) continue;
          wr.fresh();
          wr.startPoint = pt1;
          wr.endPoint = pt2;
          wr.singleWrap = count === 1;
          const code = this.wrapPathSegment(ws, pt1, pt2, wr);
          results[i] = code;
          if (code === MANDATORY_WRAP) {
            best.copyFrom(wr);
            ws.setPrevious(wr);
            break;
          }
          if (code === WRAPPED) {
            const change = this.pathLengthChange(ws, wr);
            if (change < minLengthChange) {
              best.copyFrom(wr);
              ws.setPrevious(wr);
              minLengthChange = change;
            }
          }
        }

        if (best.surfaceCount === 0) ws.setPrevious(null);
        else {
          ws.wrapLength = best.wrapPathLength;
          ws.toGround(best.r1, ws.r1g);
          ws.toGround(best.r2, ws.r2g);
          this.insertWrapPoints(wi, best.endPoint);
          ws.inPath = true;
        }
      }

      const length = this.calcLength();
      this.passLength = length;
      if (Math.abs(length - lastLength) < PASS_TOLERANCE) break;
      lastLength = length;

      if (kk === 0 && count > 1 && results[0] === NO_WRAP && results[1] === INSIDE_RADIUS) {
        order[0] = 1;
        order[1] = 0;
        this.removeWrapPoints(0);
        this.passLength = Number.NaN;
      }
    }
  }

  /** WrapObject::wrapPathSegment: the segment's ends into the wrap frame, wrapLine, tangent points back. */
  private wrapPathSegment(ws: CompiledWrap, pt1: number, pt2: number, wr: WrapResult): WrapAction {
    // the segment's ends where they are now (PathPoint::getLocation in its frame), not the cached positions
    this.entryLocation(this.current[pt1]!, ga);
    this.entryLocation(this.current[pt2]!, gb);
    ws.toLocal(ga, la);
    ws.toLocal(gb, lb);
    // A single wrap runs one pass, each segment once: nothing to recall (two segments with the same ends would
    // get the same answer anew, wrapLine being a function of the ends and the previous result).
    const memo = !wr.singleWrap;
    if (memo) {
      const recalled = ws.recall(la, lb, wr);
      if (recalled >= 0) return recalled as WrapAction;
    }
    let action: WrapAction;
    switch (ws.kind) {
      case KIND_CYLINDER:
        // headless OpenSim draws no path, so a single wrap's helix is one chord, unrefined; the refined helix of
        // several wraps is kept for drawing rather than as OpenSim's 2 mm surface points
        // keyed by the pass too: a path's passes wrap the same segment over different geometry (the other
        // wraps' tangent points in the path or not), and each pass starts best where the same pass ended
        if (ws.warm !== null) {
          ws.warm.segment = segmentKey(this.current[pt1]!, this.current[pt2]!) + SEGMENT_KEYS * this.pass;
        }
        action = wrapCylinder(ws, la, lb, wr, !wr.singleWrap, false, ws.warm).action;
        break;
      case KIND_SPHERE:
        action = wrapSphere(ws, la, lb, wr);
        break;
      case KIND_ELLIPSOID:
        action = wrapEllipsoid(ws, ws.method, la, lb, ws.previous, wr).action;
        break;
      default:
        action = wrapTorus(ws, la, lb, wr);
    }
    if (memo) ws.remember(la, lb, action, wr);
    return action;
  }

  /** GeometryPath::calcPathLengthChange: the wrapped segment's length less the straight one's. */
  private pathLengthChange(ws: CompiledWrap, wr: WrapResult): number {
    this.entryPosition(this.current[wr.startPoint]!, pa);
    this.entryPosition(this.current[wr.endPoint]!, pb);
    ws.toGround(wr.r1, ga);
    ws.toGround(wr.r2, gb);
    const straight = distance(pa, pb);
    let wrapped = distance(pa, ga);
    wrapped += wr.wrapPathLength;
    wrapped += distance(pb, gb);
    return wrapped - straight;
  }

  /** GeometryPath::calcLengthAfterPathComputation. */
  private calcLength(): number {
    let length = 0.0;
    const c = this.current;
    this.entryPosition(c[0]!, pa);
    for (let i = 1; i < this.currentLength; i++) {
      const e1 = c[i - 1]!;
      const e2 = c[i]!;
      this.entryPosition(e2, pb);
      const o1 = this.entryObject(e1);
      const o2 = this.entryObject(e2);
      if (o1 >= 0 && o2 >= 0 && o1 === o2) {
        const k = -e2 - 1;
        if ((k & 1) === 1) length += this.wraps[k >> 1]!.wrapLength;
      } else length += distance(pa, pb);
      copy(pa, pb);
    }
    return length;
  }

  /**
   * GeometryPath::computeLengtheningSpeed after the last compute: the sum over the path's segments of the
   * ends' relative velocity along the segment (Point::calcSpeedBetween, which reads the cached positions).
   * `pointVelocities`: every path point's velocity in ground (3 per point, a MovingPathPoint's own motion
   * included); `bodyTwists`: per body index its angular velocity and its origin's velocity in ground (6), read
   * for the wrap objects' bodies, whose tangent points move with them.
   */
  lengtheningSpeed(pointVelocities: ArrayLike<number>, bodyTwists: ArrayLike<number>): number {
    let speed = 0.0;
    const c = this.current;
    for (let i = 0; i + 1 < this.currentLength; i++) {
      const e1 = c[i]!;
      const e2 = c[i + 1]!;
      this.entryPosition(e1, pa);
      this.entryPosition(e2, pb);
      const rx = pa[0]! - pb[0]!;
      const ry = pa[1]! - pb[1]!;
      const rz = pa[2]! - pb[2]!;
      const d = Math.sqrt(rx * rx + ry * ry + rz * rz);
      this.entryVelocity(e1, pointVelocities, bodyTwists, va);
      this.entryVelocity(e2, pointVelocities, bodyTwists, vb);
      const vx = va[0]! - vb[0]!;
      const vy = va[1]! - vb[1]!;
      const vz = va[2]! - vb[2]!;
      if (d < EPS) speed += Math.sqrt(vx * vx + vy * vy + vz * vz);
      else speed += vx * (rx / d) + vy * (ry / d) + vz * (rz / d);
    }
    return speed;
  }

  /** An entry's velocity in ground (a tangent point: fixed on its wrap object's body, where it is now). */
  private entryVelocity(
    e: number,
    pointVelocities: ArrayLike<number>,
    bodyTwists: ArrayLike<number>,
    out: V3,
  ): void {
    if (e >= 0) {
      out[0] = pointVelocities[3 * e]!;
      out[1] = pointVelocities[3 * e + 1]!;
      out[2] = pointVelocities[3 * e + 2]!;
      return;
    }
    const body = this.entryBody(e);
    this.entryLocation(e, ga);
    const o = 12 * body + 9;
    const rx = ga[0]! - this.bodyPoses[o]!;
    const ry = ga[1]! - this.bodyPoses[o + 1]!;
    const rz = ga[2]! - this.bodyPoses[o + 2]!;
    const t = 6 * body;
    const wx = bodyTwists[t]!;
    const wy = bodyTwists[t + 1]!;
    const wz = bodyTwists[t + 2]!;
    out[0] = bodyTwists[t + 3]! + (wy * rz - wz * ry);
    out[1] = bodyTwists[t + 4]! + (wz * rx - wx * rz);
    out[2] = bodyTwists[t + 5]! + (wx * ry - wy * rx);
  }

  /**
   * GeometryPath::produceForces with a tension of 1: the point forces (ground) on the bodies, one per point
   * of `current` that has a segment to another body. A MovingPathPoint's own motion in its body adds a
   * generalized force (its dP/dq along its force), which the caller adds: `forceEntry` names the point.
   */
  forces(): number {
    let n = 0;
    let previousBody = -1;
    let pdx = 0;
    let pdy = 0;
    let pdz = 0;
    const c = this.current;
    for (let i = 0; i < this.currentLength; i++) {
      const e = c[i]!;
      const body = this.entryBody(e);
      let fx = 0;
      let fy = 0;
      let fz = 0;
      if (previousBody >= 0 && body !== previousBody) {
        fx -= pdx;
        fy -= pdy;
        fz -= pdz;
      }
      const next = i < this.currentLength - 1 ? c[i + 1]! : null;
      if (next !== null && this.entryBody(next) !== body) {
        this.entryPosition(e, pa);
        this.entryPosition(next, pb);
        let dx = pb[0]! - pa[0]!;
        let dy = pb[1]! - pa[1]!;
        let dz = pb[2]! - pa[2]!;
        const d = Math.sqrt(dx * dx + dy * dy + dz * dz);
        if (d < SIGNIFICANT_REAL) {
          // Two points on two bodies in one place (a wrap's tangent point on the insertion, where it dips into
          // the wrap object: the thoracoscapular shoulder's PectoralisMinor on the thorax): OpenSim's direction
          // is NaN there (its moment arms too, and a run's forces), here the segment pulls neither body, the
          // tension reaching both along their other segments.
          dx = 0;
          dy = 0;
          dz = 0;
        } else {
          dx /= d;
          dy /= d;
          dz /= d;
        }
        fx += dx;
        fy += dy;
        fz += dz;
        previousBody = body;
        pdx = dx;
        pdy = dy;
        pdz = dz;
      } else {
        previousBody = -1;
        pdx = 0;
        pdy = 0;
        pdz = 0;
      }
      if (fx !== 0 || fy !== 0 || fz !== 0) {
        // applied where the point is now (its location on its frame); the directions came from the cache
        this.entryLocation(e, pa);
        this.forceEntry[n] = e;
        this.forceBody[n] = body;
        this.forcePoint[3 * n] = pa[0]!;
        this.forcePoint[3 * n + 1] = pa[1]!;
        this.forcePoint[3 * n + 2] = pa[2]!;
        this.forceVector[3 * n] = fx;
        this.forceVector[3 * n + 1] = fy;
        this.forceVector[3 * n + 2] = fz;
        n++;
      }
    }
    this.forceCount = n;
    return n;
  }
}

const va = v3();
const axis = v3();
const vb = v3();

/** The two entries of `current` a segment joins, as one number (entries lie within -2048 .. 2047). */
function segmentKey(e1: number, e2: number): number {
  return 4096 * (e1 + 2048) + (e2 + 2048);
}
/** segmentKey's count of keys. */
const SEGMENT_KEYS = 4096 * 4096;

function distance(a: V3, b: V3): number {
  const x = a[0]! - b[0]!;
  const y = a[1]! - b[1]!;
  const z = a[2]! - b[2]!;
  return Math.sqrt(x * x + y * y + z * z);
}
