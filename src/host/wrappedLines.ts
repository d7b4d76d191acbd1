// The drawn lines of a loaded model's wrapping muscles: each wrapped muscle's path over its wrap objects at the
// frame's pose, its wraps' surface points in place of their tangent points, by a WrappedPath of its own (the
// simulation's keeps what its last wrap found; a second instance for drawing leaves its doubles alone).
import { bodyIndexOf, kinematicTree } from '../model/kinematics/tree.ts';
import { quatToMatrix } from '../model/math/quat.ts';
import { CompiledPoint, coordinateRanges } from '../model/path/point.ts';
import { type WrapEntry, WrappedPath } from '../model/path/wrap/wrappedPath.ts';
import type { AnyModel } from '../model/schema.ts';

/** Most surface points drawn per wrap (a point every 2 mm over a 10 cm wrap). */
export const SURFACE_SLOTS = 48;

interface Wrapped {
  readonly muscle: number;
  readonly points: readonly CompiledPoint[];
  readonly bodies: Int32Array;
  readonly path: WrappedPath;
  readonly ground: Float64Array;
  readonly active: boolean[];
}

export class WrappedLines {
  /** Muscles (model order) that wrap. */
  readonly muscles: ReadonlySet<number>;
  private readonly wrapped: readonly Wrapped[];
  /** 12 numbers per tree body (rotation row-major, origin), ground first. */
  private readonly wrapPoses: Float64Array;
  private readonly local = new Float64Array(3);
  private readonly surface = new Float64Array(3 * SURFACE_SLOTS);

  constructor(model: AnyModel) {
    const tree = kinematicTree(model);
    const indexOf = (c: string) => tree.coordinateIndex.get(c)!;
    const rangeOf = coordinateRanges(model.coordinates);
    this.wrapped = model.muscles.flatMap((m, muscle) => {
      if ((m.wraps?.length ?? 0) === 0) return [];
      const points = m.path.map((p) => CompiledPoint.of(p, indexOf, rangeOf));
      const bodies = Int32Array.from(points, (p) => bodyIndexOf(tree, p.body));
      const entries: WrapEntry[] = m.wraps!.map((pathWrap) => {
        const object = model.wrapObjects!.find((o) => o.name === pathWrap.wrapObject)!;
        return { pathWrap, object, body: bodyIndexOf(tree, object.body) };
      });
      return [
        {
          muscle,
          points,
          bodies,
          path: new WrappedPath(entries, Array.from(bodies)),
          ground: new Float64Array(3 * points.length),
          active: points.map(() => true),
        },
      ];
    });
    this.muscles = new Set(this.wrapped.map((w) => w.muscle));
    this.wrapPoses = new Float64Array(12 * tree.bodies.length);
    this.wrapPoses.set([1, 0, 0, 0, 1, 0, 0, 0, 1], 0);
  }

  /** Slots a muscle's line needs: its points, and SURFACE_SLOTS per wrap when it wraps. */
  static capacity(model: AnyModel, muscle: number): number {
    const m = model.muscles[muscle]!;
    return m.path.length + (m.wraps?.length ?? 0) * SURFACE_SLOTS;
  }

  /**
   * Every wrapped muscle's line at these body poses (7 a model body, tree order without ground: position,
   * quaternion) and coordinates, into `points` from each muscle's first slot; `count` gets its point count.
   */
  update(
    poses: Float64Array,
    q: Float64Array,
    first: readonly number[],
    points: Float32Array,
    count: Float32Array,
    stride: number,
    countOffset: number,
  ): void {
    const wp = this.wrapPoses;
    for (let b = 0; 7 * b < poses.length; b++) {
      const o = 7 * b;
      const r = 12 * (b + 1);
      quatToMatrix(poses, o + 3, wp, r);
      wp[r + 9] = poses[o]!;
      wp[r + 10] = poses[o + 1]!;
      wp[r + 11] = poses[o + 2]!;
    }
    const l = this.local;
    for (const m of this.wrapped) {
      m.points.forEach((p, i) => {
        p.local(q, l, 0);
        const r = 12 * m.bodies[i]!;
        for (let a = 0; a < 3; a++) {
          m.ground[3 * i + a] =
            wp[r + 3 * a]! * l[0]! + wp[r + 3 * a + 1]! * l[1]! + wp[r + 3 * a + 2]! * l[2]! + wp[r + 9 + a]!;
        }
        m.active[i] = p.isActive(q);
      });
      const path = m.path;
      path.compute(m.ground, m.active, wp);
      const capacity = first[m.muscle + 1]! - first[m.muscle]!;
      let n = 0;
      const put = (x: number, y: number, z: number) => {
        if (n >= capacity) return;
        const s = 3 * (first[m.muscle]! + n++);
        points[s] = x;
        points[s + 1] = y;
        points[s + 2] = z;
      };
      for (let k = 0; k < path.currentLength; k++) {
        const e = path.current[k]!;
        if (e >= 0) {
          put(m.ground[3 * e]!, m.ground[3 * e + 1]!, m.ground[3 * e + 2]!);
          continue;
        }
        const t = -e - 1;
        // A wrap's first tangent point: its surface points from r1 to r2 stand in for both.
        if ((t & 1) === 1) continue;
        const s = this.surface;
        const c = path.surfacePoints(t >> 1, s);
        for (let i = 0; i < c; i++) put(s[3 * i]!, s[3 * i + 1]!, s[3 * i + 2]!);
      }
      count[stride * m.muscle + countOffset] = n;
    }
  }
}
