// Reads tests/fixtures/opensim/wrap.json (scripts/reference/wrap.py): small wrapping models and arm26, with
// every body's pose and twist per sample, so the tests rebuild the paths without OpenSim or the .osim.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { parseQuadrant, parseWrapMethod, type WrapObject } from '../../src/model/path/wrap/types.ts';
import { type WrapEntry, WrappedPath } from '../../src/model/path/wrap/wrappedPath.ts';

interface BodySample {
  /** Row-major rotation in ground, origin in ground. */
  rotation: number[];
  origin: number[];
  /** Per coordinate: angular velocity, then the body origin's velocity, per unit speed. */
  twist: Record<string, number[]>;
}
interface PathSample {
  length: number;
  /** Whether each path point is in the path (a ConditionalPathPoint's range). */
  active: boolean[];
  momentArm: Record<string, number>;
  dLdq: Record<string, number>;
  /** getLengtheningSpeed with the coordinate's speed 1, the others 0. */
  speed: Record<string, number>;
  /** OpenSim's PathWrapPoints of the current path: name, then x y z in ground. */
  tangentPoints: (string | number)[][];
}
export interface WrapSample {
  pose: Record<string, number>;
  bodies: Record<string, BodySample>;
  paths: Record<string, PathSample>;
}
interface PathJson {
  points: { name: string; body: string; location: [number, number, number] }[];
  wraps: { wrapObject: string; method: string; range: [number, number] }[];
}
export interface WrapCase {
  name: string;
  coordinates: string[];
  wrapObjects: (Omit<WrapObject, 'quadrant'> & { quadrant: string })[];
  paths: Record<string, PathJson>;
  samples: WrapSample[];
}
export interface WrapFixture {
  opensim: string;
  fd_step: number;
  cases: WrapCase[];
  arm26: WrapCase;
  rajagopal: WrapCase;
  shoulder: WrapCase;
}

export function loadWrapFixture(): WrapFixture {
  const path = fileURLToPath(new URL('../fixtures/opensim/wrap.json', import.meta.url));
  return JSON.parse(readFileSync(path, 'utf8')) as WrapFixture;
}

/** One of a case's paths, ready to place at a sample. */
export class FixturePath {
  readonly bodies: string[];
  readonly path: WrappedPath;
  readonly points: Float64Array;
  readonly poses: Float64Array;
  private readonly velocities: Float64Array;
  private readonly twists: Float64Array;

  constructor(
    readonly fixture: WrapCase,
    readonly name: string,
  ) {
    this.bodies = Object.keys(fixture.samples[0]!.bodies);
    const objects = new Map<string, WrapObject>();
    for (const o of fixture.wrapObjects)
      objects.set(o.name, { ...o, quadrant: parseQuadrant(o.quadrant) } as WrapObject);
    const p = fixture.paths[name]!;
    const entries: WrapEntry[] = p.wraps.map((w) => {
      const object = objects.get(w.wrapObject)!;
      return {
        pathWrap: { wrapObject: w.wrapObject, method: parseWrapMethod(w.method), range: w.range },
        object,
        body: this.bodies.indexOf(object.body),
      };
    });
    this.path = new WrappedPath(
      entries,
      p.points.map((pt) => this.bodies.indexOf(pt.body)),
    );
    this.points = new Float64Array(3 * p.points.length);
    this.poses = new Float64Array(12 * this.bodies.length);
    this.velocities = new Float64Array(3 * p.points.length);
    this.twists = new Float64Array(6 * this.bodies.length);
  }

  /** The lengthening speed at unit speed of a coordinate (after compute at that sample). */
  lengtheningSpeed(s: WrapSample, coordinate: string): number {
    this.bodies.forEach((b, i) => {
      this.twists.set(s.bodies[b]!.twist[coordinate]!, 6 * i);
    });
    this.fixture.paths[this.name]!.points.forEach((pt, i) => {
      const body = s.bodies[pt.body]!;
      const t = body.twist[coordinate]!;
      const rx = this.points[3 * i]! - body.origin[0]!;
      const ry = this.points[3 * i + 1]! - body.origin[1]!;
      const rz = this.points[3 * i + 2]! - body.origin[2]!;
      this.velocities[3 * i] = t[3]! + (t[1]! * rz - t[2]! * ry);
      this.velocities[3 * i + 1] = t[4]! + (t[2]! * rx - t[0]! * rz);
      this.velocities[3 * i + 2] = t[5]! + (t[0]! * ry - t[1]! * rx);
    });
    return this.path.lengtheningSpeed(this.velocities, this.twists);
  }

  /** Places the points and body poses of a sample and wraps the path; returns its length. */
  compute(s: WrapSample): number {
    this.bodies.forEach((b, i) => {
      this.poses.set(s.bodies[b]!.rotation, 12 * i);
      this.poses.set(s.bodies[b]!.origin, 12 * i + 9);
    });
    this.fixture.paths[this.name]!.points.forEach((pt, i) => {
      const body = s.bodies[pt.body]!;
      const r = body.rotation;
      const l = pt.location;
      for (let k = 0; k < 3; k++)
        this.points[3 * i + k] =
          body.origin[k]! + r[3 * k]! * l[0] + r[3 * k + 1]! * l[1] + r[3 * k + 2]! * l[2];
    });
    return this.path.compute(this.points, s.paths[this.name]!.active, this.poses);
  }

  /** The generalized force per unit tension about a coordinate: the path's point forces times their Jacobians. */
  generalizedForce(s: WrapSample, coordinate: string): number {
    const wp = this.path;
    wp.forces();
    let g = 0;
    for (let k = 0; k < wp.forceCount; k++) {
      const body = s.bodies[this.bodies[wp.forceBody[k]!]!]!;
      const t = body.twist[coordinate]!;
      const rx = wp.forcePoint[3 * k]! - body.origin[0]!;
      const ry = wp.forcePoint[3 * k + 1]! - body.origin[1]!;
      const rz = wp.forcePoint[3 * k + 2]! - body.origin[2]!;
      const vx = t[3]! + t[1]! * rz - t[2]! * ry;
      const vy = t[4]! + t[2]! * rx - t[0]! * rz;
      const vz = t[5]! + t[0]! * ry - t[1]! * rx;
      g += vx * wp.forceVector[3 * k]! + vy * wp.forceVector[3 * k + 1]! + vz * wp.forceVector[3 * k + 2]!;
    }
    return g;
  }
}
