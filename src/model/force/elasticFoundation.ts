// OpenSim's ElasticFoundationForce (opensim-core OpenSim/Simulation/Model/ElasticFoundationForce.cpp), which wraps
// Simbody's SimTK::ElasticFoundationForce (simbody Simbody/src/ElasticFoundationForce.cpp) over a
// GeneralContactSubsystem contact set of the force's geometry. Each ContactMesh carries a spring at every face's
// centroid with the face's area (src/model/mesh/contactMesh.ts); per step, for each mesh and each other surface of
// its set (a ContactHalfSpace or ContactSphere; two meshes: addMeshPair):
// - the faces the contact tracker reports inside the other surface (SimTKmath/Geometry/src/
//   CollisionDetectionAlgorithm.cpp: HalfSpaceTriangleMesh, a face with a corner in the half-space;
//   SphereTriangleMesh, a face nearer the centre than the radius), in face order (a std::set);
// - of those, each face whose centroid is inside the other surface (its findNearestPoint: a half-space's x >= 0,
//   ContactGeometry_HalfSpace.cpp; a sphere's |p| <= r, ContactGeometry_Sphere.cpp; the tracker's faces hold
//   every such face, so the centroid test alone decides), not on its surface, gets a spring from the centroid to
//   the nearest surface point (the half-space's face under it; the sphere's surface along the radius): depth d =
//   that distance, direction n from the centroid to the point;
// - v = v_other - v_mesh of the two bodies' points at the surface point, v_n = v . n, v_t = v - v_n n;
//   f = stiffness * area * d * (1 + dissipation * v_n); a spring with f <= 0 pulls nothing (no stop, unlike
//   HuntCrossley's set); friction (the Stribeck-like law, the mesh's own coefficients) f (min(v_t / v_tr, 1)
//   (u_d + 2 (u_s - u_d) / (1 + (v_t / v_tr)^2)) + u_v v_t) along v_t;
// - F = f n + friction acts on the mesh's body at the surface point and -F on the other's.
// Two meshes: each one's faces whose centroid is inside the other (TriangleMesh::findNearestPoint), their areas
// halved (areaScale 0.5), when the two surfaces cross.
// Wrenches are a body's force and torque about its frame's origin, in ground (WRENCH_STRIDE), as the contact
// forces' (huntCrossley.ts).
import { addForceAt, bodyFrameInGround, pointVelocityInto } from '../kinematics/bodyPoint.ts';
import * as m3 from '../math/mat3.ts';
import type { ContactTriangleMesh } from '../mesh/contactMesh.ts';
import type { AnyModel, ContactGeometry } from '../schema.ts';
import type { ContactRates } from './contactRate.ts';

/** A mesh's springs and material in one ElasticFoundationForce (Simbody's Parameters of setBodyParameters). */
export interface ElasticMesh {
  readonly name: string;
  /** Index of its body in the poses (-1: the ground); `host` the body its force acts on (itself or its weld's). */
  readonly body: number;
  readonly host: number;
  /** Its frame in its body: rotation (row-major) then translation (12). */
  readonly frame: Float64Array;
  readonly mesh: ContactTriangleMesh;
  /** N/m^3 (per unit area and depth), s/m, and the friction coefficients (the viscous one s/m). */
  readonly stiffness: number;
  readonly dissipation: number;
  readonly staticFriction: number;
  readonly dynamicFriction: number;
  readonly viscousFriction: number;
}

/** A ContactHalfSpace (the half x > 0 of its frame) or ContactSphere (radius about its frame's origin) of the set. */
export interface ElasticOther {
  readonly name: string;
  readonly kind: 'halfSpace' | 'sphere';
  readonly body: number;
  readonly host: number;
  readonly frame: Float64Array;
  /** m; Infinity for a half-space. */
  readonly radius: number;
}

/** One ElasticFoundationForce: each mesh with each other surface of its set, and its transition velocity. */
export interface ElasticSet {
  readonly name: string;
  readonly pairs: readonly { readonly mesh: ElasticMesh; readonly other: ElasticOther }[];
  /** Each two meshes of the set (the file's order). */
  readonly meshPairs: readonly { readonly a: ElasticMesh; readonly b: ElasticMesh }[];
  readonly transitionVelocity: number;
}

/**
 * The model's ElasticFoundationForces as contact sets: their meshes from `meshes` (by geometry name), their
 * geometry on the bodies `bodyIndex` numbers (-1 for the ground, undefined for a body not simulated: an error).
 */
export function elasticSets(
  model: AnyModel,
  meshes: ReadonlyMap<string, ContactTriangleMesh>,
  bodyIndex: (body: string) => number | undefined,
  hostOf: (body: number) => number = (body) => body,
): ElasticSet[] {
  const geometry = new Map((model.contactGeometry ?? []).map((g) => [g.name, g]));
  return (model.elasticForces ?? []).map((f) => {
    const place = (name: string) => {
      const g = geometry.get(name);
      if (g === undefined)
        throw new Error(`ElasticFoundationForce ${f.name}: unknown contact geometry ${name}`);
      const body = g.body === 'ground' ? -1 : bodyIndex(g.body);
      if (body === undefined)
        throw new Error(`ElasticFoundationForce ${f.name}: ${name} is on unknown body ${g.body}`);
      return { g, body, host: body < 0 ? body : hostOf(body), frame: geometryFrame(g) };
    };
    const surfaces = f.parameters.flatMap((p) => p.geometry.map((name) => ({ p, ...place(name) })));
    const elastic: ElasticMesh[] = [];
    const others: ElasticOther[] = [];
    for (const { p, g, body, host, frame } of surfaces) {
      if (g.kind === 'mesh') {
        const mesh = meshes.get(g.name);
        if (mesh === undefined)
          throw new Error(`ContactMesh '${g.name}': its mesh file '${g.file}' was not given`);
        elastic.push({
          name: g.name,
          body,
          host,
          frame,
          mesh,
          stiffness: p.stiffness,
          dissipation: p.dissipation,
          staticFriction: p.staticFriction,
          dynamicFriction: p.dynamicFriction,
          viscousFriction: p.viscousFriction,
        });
      } else {
        others.push({
          name: g.name,
          kind: g.kind,
          body,
          host,
          frame,
          radius: g.kind === 'sphere' ? g.radius : Number.POSITIVE_INFINITY,
        });
      }
    }
    return {
      name: f.name,
      transitionVelocity: f.transitionVelocity,
      pairs: elastic.flatMap((mesh) => others.map((other) => ({ mesh, other }))),
      meshPairs: elastic.flatMap((a, i) => elastic.slice(i + 1).map((b) => ({ a, b }))),
    };
  });
}

/** ContactGeometry::getTransform: the body-fixed X-Y-Z rotation of `orientation`, then `location`. */
function geometryFrame(g: ContactGeometry): Float64Array {
  const r = m3.fromBodyFixedXYZ(g.orientation[0], g.orientation[1], g.orientation[2]);
  return Float64Array.of(...r, g.location[0], g.location[1], g.location[2]);
}

/**
 * Every ElasticFoundationForce's spring forces at a state: the bodies' poses (POSE_STRIDE) and velocities
 * (VELOCITY_STRIDE), added into the wrenches (WRENCH_STRIDE). Allocates nothing a call.
 */
export class ElasticFoundationForces {
  private readonly rotation = new Float64Array(9);
  /** The mesh's and the other surface's frames in ground (rotation 9, origin 3 each). */
  private readonly meshFrame = new Float64Array(12);
  private readonly otherFrame = new Float64Array(12);
  private readonly v1 = new Float64Array(3);
  private readonly v2 = new Float64Array(3);
  /** The rates a step notes its springs in (add), or null. */
  private rates: ContactRates | null = null;
  /** A nearest point (nearestOnMesh's out, in the other mesh's frame). */
  private readonly near = new Float64Array(3);
  /** Per mesh pair: each side's faces inside the other and their nearest points there, in that mesh's frame. */
  private readonly insideA: Int32Array;
  private readonly insideB: Int32Array;
  private readonly nearA: Float64Array;
  private readonly nearB: Float64Array;

  constructor(readonly sets: readonly ElasticSet[]) {
    const most = Math.max(
      0,
      ...sets.flatMap((s) => s.meshPairs.flatMap((p) => [p.a.mesh.areas.length, p.b.mesh.areas.length])),
    );
    this.insideA = new Int32Array(most);
    this.insideB = new Int32Array(most);
    this.nearA = new Float64Array(3 * most);
    this.nearB = new Float64Array(3 * most);
  }

  /** Adds every set's spring forces at (poses, velocities) into wrenches, and notes them in `rates`. */
  add(
    poses: Float64Array,
    velocities: Float64Array,
    wrenches: Float64Array,
    rates: ContactRates | null = null,
  ): void {
    this.rates = rates;
    for (const set of this.sets) {
      for (const pair of set.pairs) this.addPair(set, pair.mesh, pair.other, poses, velocities, wrenches);
      for (const pair of set.meshPairs) this.addMeshPair(set, pair.a, pair.b, poses, velocities, wrenches);
    }
  }

  private frameInGround(body: number, frame: Float64Array, poses: Float64Array, out: Float64Array): void {
    bodyFrameInGround(poses, body, frame, this.rotation, out, 0);
  }

  /** ElasticFoundationForceImpl::processContact for one mesh and one other surface. */
  private addPair(
    set: ElasticSet,
    mesh: ElasticMesh,
    other: ElasticOther,
    poses: Float64Array,
    velocities: Float64Array,
    wrenches: Float64Array,
  ): void {
    const a = this.meshFrame;
    const b = this.otherFrame;
    this.frameInGround(mesh.body, mesh.frame, poses, a);
    this.frameInGround(other.body, other.frame, poses, b);
    const m = mesh.mesh;
    const sphere = other.kind === 'sphere';
    const r = other.radius;
    // The mesh's bounding sphere clear of the other surface: no face can be inside (GeneralContactSubsystem's
    // sweep skips a sphere's pair; a half-space's it tests, finding no face). Its centroids lie in the vertices'
    // hull, so within the sphere, up to rounding (the margin).
    const cx = a[0]! * m.centre[0] + a[1]! * m.centre[1] + a[2]! * m.centre[2] + a[9]! - b[9]!;
    const cy = a[3]! * m.centre[0] + a[4]! * m.centre[1] + a[5]! * m.centre[2] + a[10]! - b[10]!;
    const cz = a[6]! * m.centre[0] + a[7]! * m.centre[1] + a[8]! * m.centre[2] + a[11]! - b[11]!;
    const bound = m.radius * (1 + BOUND_MARGIN);
    if (sphere) {
      const reach = bound + r;
      if (cx * cx + cy * cy + cz * cz > reach * reach) return;
    } else if (b[0]! * cx + b[3]! * cy + b[6]! * cz + bound < 0) return;
    const c = m.centroids;
    const faces = m.areas.length;
    for (let face = 0; face < faces; face++) {
      const x = c[3 * face]!;
      const y = c[3 * face + 1]!;
      const z = c[3 * face + 2]!;
      // The spring's position in ground, then in the other surface's frame: R_b^T (s - o_b).
      const sx = a[0]! * x + a[1]! * y + a[2]! * z + a[9]!;
      const sy = a[3]! * x + a[4]! * y + a[5]! * z + a[10]!;
      const sz = a[6]! * x + a[7]! * y + a[8]! * z + a[11]!;
      const dx = sx - b[9]!;
      const dy = sy - b[10]!;
      const dz = sz - b[11]!;
      const lx = b[0]! * dx + b[3]! * dy + b[6]! * dz;
      const ly = b[1]! * dx + b[4]! * dy + b[7]! * dz;
      const lz = b[2]! * dx + b[5]! * dy + b[8]! * dz;
      // The nearest point of the other surface, in its frame.
      let nx: number;
      let ny: number;
      let nz: number;
      if (sphere) {
        const l2 = lx * lx + ly * ly + lz * lz;
        if (!(l2 <= r * r)) continue;
        const l = Math.sqrt(l2);
        nx = (lx / l) * r;
        ny = (ly / l) * r;
        nz = (lz / l) * r;
      } else {
        if (!(lx >= 0)) continue;
        nx = 0;
        ny = ly;
        nz = lz;
      }
      this.spring(set, mesh, other, b, nx, ny, nz, sx, sy, sz, m.areas[face]!, poses, velocities, wrenches);
    }
  }

  /**
   * One spring of `mesh` at ground point s with its nearest point of the other surface n (in the other's frame
   * `b`, in ground): ElasticFoundationForceImpl::processContact's force on both bodies, of the spring's area.
   */
  private spring(
    set: ElasticSet,
    mesh: ElasticMesh,
    other: { readonly body: number; readonly host: number },
    b: Float64Array,
    nx: number,
    ny: number,
    nz: number,
    sx: number,
    sy: number,
    sz: number,
    area: number,
    poses: Float64Array,
    velocities: Float64Array,
    wrenches: Float64Array,
  ): void {
    // In ground: the spring's displacement to it.
    const px = b[0]! * nx + b[1]! * ny + b[2]! * nz + b[9]!;
    const py = b[3]! * nx + b[4]! * ny + b[5]! * nz + b[10]!;
    const pz = b[6]! * nx + b[7]! * ny + b[8]! * nz + b[11]!;
    const ex = px - sx;
    const ey = py - sy;
    const ez = pz - sz;
    const distance = Math.sqrt(ex * ex + ey * ey + ez * ez);
    if (distance === 0 || Number.isNaN(distance)) return;
    const fx0 = ex / distance;
    const fy0 = ey / distance;
    const fz0 = ez / distance;
    pointVelocityInto(poses, velocities, mesh.body, px, py, pz, this.v1, 0);
    pointVelocityInto(poses, velocities, other.body, px, py, pz, this.v2, 0);
    const vx = this.v2[0]! - this.v1[0]!;
    const vy = this.v2[1]! - this.v1[1]!;
    const vz = this.v2[2]! - this.v1[2]!;
    const vn = vx * fx0 + vy * fy0 + vz * fz0;
    const f = mesh.stiffness * area * distance * (1 + mesh.dissipation * vn);
    if (!(f > 0)) return;
    let fx = f * fx0;
    let fy = f * fy0;
    let fz = f * fz0;
    const tx = vx - vn * fx0;
    const ty = vy - vn * fy0;
    const tz = vz - vn * fz0;
    const slip = Math.sqrt(tx * tx + ty * ty + tz * tz);
    if (slip !== 0) {
      const vrel = slip / set.transitionVelocity;
      const ff =
        f *
        (Math.min(vrel, 1) *
          (mesh.dynamicFriction + (2 * (mesh.staticFriction - mesh.dynamicFriction)) / (1 + vrel * vrel)) +
          mesh.viscousFriction * slip);
      fx += (ff * tx) / slip;
      fy += (ff * ty) / slip;
      fz += (ff * tz) / slip;
    }
    addForceAt(wrenches, poses, mesh.host, px, py, pz, fx, fy, fz);
    addForceAt(wrenches, poses, other.host, px, py, pz, -fx, -fy, -fz);
    // A linear spring's slope k A; damping k A d c, and friction's slope at small slip.
    this.rates?.note(
      mesh.host,
      other.host,
      mesh.stiffness * area,
      mesh.stiffness * area * distance * mesh.dissipation +
        f *
          ((mesh.dynamicFriction + 2 * (mesh.staticFriction - mesh.dynamicFriction)) /
            set.transitionVelocity +
            mesh.viscousFriction),
    );
  }

  /**
   * Two meshes (CollisionDetectionAlgorithm::TriangleMeshTriangleMesh, then processContact for each with its
   * areas halved): each face whose centroid is inside the other mesh (its nearest point there on a face whose
   * outward normal points away from the centroid, TriangleMesh::findNearestPoint), when the two surfaces cross
   * (a side has faces inside and faces out: the tracker reports nothing without a pair of crossing triangles, so
   * nothing for a mesh wholly inside the other). The tracker's faces (the crossing ones and those a ray or its
   * flood fill finds inside) hold every face the centroid test keeps, so the test alone decides.
   */
  private addMeshPair(
    set: ElasticSet,
    a: ElasticMesh,
    b: ElasticMesh,
    poses: Float64Array,
    velocities: Float64Array,
    wrenches: Float64Array,
  ): void {
    const fa = this.meshFrame;
    const fb = this.otherFrame;
    this.frameInGround(a.body, a.frame, poses, fa);
    this.frameInGround(b.body, b.frame, poses, fb);
    // The bounding spheres apart: no face of either inside the other.
    const ca = a.mesh.centre;
    const cb = b.mesh.centre;
    const dx =
      fa[0]! * ca[0] +
      fa[1]! * ca[1] +
      fa[2]! * ca[2] +
      fa[9]! -
      (fb[0]! * cb[0] + fb[1]! * cb[1] + fb[2]! * cb[2] + fb[9]!);
    const dy =
      fa[3]! * ca[0] +
      fa[4]! * ca[1] +
      fa[5]! * ca[2] +
      fa[10]! -
      (fb[3]! * cb[0] + fb[4]! * cb[1] + fb[5]! * cb[2] + fb[10]!);
    const dz =
      fa[6]! * ca[0] +
      fa[7]! * ca[1] +
      fa[8]! * ca[2] +
      fa[11]! -
      (fb[6]! * cb[0] + fb[7]! * cb[1] + fb[8]! * cb[2] + fb[11]!);
    const reach = (a.mesh.radius + b.mesh.radius) * (1 + BOUND_MARGIN);
    if (dx * dx + dy * dy + dz * dz > reach * reach) return;
    const na = this.inside(a.mesh, fa, b.mesh, fb, this.insideA, this.nearA);
    const nb = this.inside(b.mesh, fb, a.mesh, fa, this.insideB, this.nearB);
    const crossing = (na > 0 && na < a.mesh.areas.length) || (nb > 0 && nb < b.mesh.areas.length);
    if (!crossing) return;
    this.springsOf(set, a, fa, b, fb, na, this.insideA, this.nearA, poses, velocities, wrenches);
    this.springsOf(set, b, fb, a, fa, nb, this.insideB, this.nearB, poses, velocities, wrenches);
  }

  /** Mesh m's springs inside the other mesh, at half their areas (processContact's areaScale for two meshes). */
  private springsOf(
    set: ElasticSet,
    m: ElasticMesh,
    fm: Float64Array,
    other: ElasticMesh,
    fo: Float64Array,
    count: number,
    faces: Int32Array,
    near: Float64Array,
    poses: Float64Array,
    velocities: Float64Array,
    wrenches: Float64Array,
  ): void {
    const c = m.mesh.centroids;
    for (let k = 0; k < count; k++) {
      const face = faces[k]!;
      const x = c[3 * face]!;
      const y = c[3 * face + 1]!;
      const z = c[3 * face + 2]!;
      const sx = fm[0]! * x + fm[1]! * y + fm[2]! * z + fm[9]!;
      const sy = fm[3]! * x + fm[4]! * y + fm[5]! * z + fm[10]!;
      const sz = fm[6]! * x + fm[7]! * y + fm[8]! * z + fm[11]!;
      this.spring(
        set,
        m,
        other,
        fo,
        near[3 * k]!,
        near[3 * k + 1]!,
        near[3 * k + 2]!,
        sx,
        sy,
        sz,
        0.5 * m.mesh.areas[face]!,
        poses,
        velocities,
        wrenches,
      );
    }
  }

  /**
   * The faces of mesh m (frame fm in ground) whose centroid is inside mesh o (frame fo), in face order, into
   * `faces`, their nearest points of o (in o's frame) into `near`; returns how many.
   */
  private inside(
    m: ContactTriangleMesh,
    fm: Float64Array,
    o: ContactTriangleMesh,
    fo: Float64Array,
    faces: Int32Array,
    near: Float64Array,
  ): number {
    let count = 0;
    const c = m.centroids;
    const reach = o.radius;
    for (let face = 0; face < m.areas.length; face++) {
      const x = c[3 * face]!;
      const y = c[3 * face + 1]!;
      const z = c[3 * face + 2]!;
      const dx = fm[0]! * x + fm[1]! * y + fm[2]! * z + fm[9]! - fo[9]!;
      const dy = fm[3]! * x + fm[4]! * y + fm[5]! * z + fm[10]! - fo[10]!;
      const dz = fm[6]! * x + fm[7]! * y + fm[8]! * z + fm[11]! - fo[11]!;
      const lx = fo[0]! * dx + fo[3]! * dy + fo[6]! * dz;
      const ly = fo[1]! * dx + fo[4]! * dy + fo[7]! * dz;
      const lz = fo[2]! * dx + fo[5]! * dy + fo[8]! * dz;
      // Beyond the other's bounding sphere: outside.
      const ox = lx - o.centre[0];
      const oy = ly - o.centre[1];
      const oz = lz - o.centre[2];
      if (ox * ox + oy * oy + oz * oz > reach * reach) continue;
      if (!nearestOnMesh(o, lx, ly, lz, this.near)) continue;
      faces[count] = face;
      near[3 * count] = this.near[0]!;
      near[3 * count + 1] = this.near[1]!;
      near[3 * count + 2] = this.near[2]!;
      count++;
    }
    return count;
  }
}

/** Relative slack on a mesh's bounding sphere (its centroids are within it up to rounding). */
const BOUND_MARGIN = 1e-9;

/** Simbody's 100 * Eps: distances this close are ties (OBBTreeNodeImpl::findNearestPoint). */
const TIE = 100 * Number.EPSILON;

/**
 * TriangleMesh::findNearestPoint: the mesh's nearest point to (x, y, z) (its frame) into out, and whether the
 * point is inside (its offset from the nearest point against that face's outward normal). Every face is tried
 * (a face farther than the best by its bounding sphere skipped); of two as near within TIE, the one the offset
 * is more normal to, as Simbody's leaf search keeps.
 */
function nearestOnMesh(m: ContactTriangleMesh, x: number, y: number, z: number, out: Float64Array): boolean {
  let best = Number.POSITIVE_INFINITY;
  let bestFace = -1;
  let bx = 0;
  let by = 0;
  let bz = 0;
  const c = m.centroids;
  const n = m.normals;
  const p = m.positions;
  const t = m.triangles;
  for (let f = 0; f < m.areas.length; f++) {
    const cx = c[3 * f]! - x;
    const cy = c[3 * f + 1]! - y;
    const cz = c[3 * f + 2]! - z;
    const lower = Math.sqrt(cx * cx + cy * cy + cz * cz) - m.faceRadii[f]!;
    if (lower > 0 && lower * lower > best * (1 + TIE)) continue;
    // Eberly's distance from a point to a triangle (ContactGeometry_TriangleMesh.cpp findNearestPointToFace).
    const v1 = 3 * t[3 * f]!;
    const v2 = 3 * t[3 * f + 1]!;
    const v3 = 3 * t[3 * f + 2]!;
    const e0x = p[v2]! - p[v1]!;
    const e0y = p[v2 + 1]! - p[v1 + 1]!;
    const e0z = p[v2 + 2]! - p[v1 + 2]!;
    const e1x = p[v3]! - p[v1]!;
    const e1y = p[v3 + 1]! - p[v1 + 1]!;
    const e1z = p[v3 + 2]! - p[v1 + 2]!;
    const qx = p[v1]! - x;
    const qy = p[v1 + 1]! - y;
    const qz = p[v1 + 2]! - z;
    const a = e0x * e0x + e0y * e0y + e0z * e0z;
    const b = e0x * e1x + e0y * e1y + e0z * e1z;
    const cc = e1x * e1x + e1y * e1y + e1z * e1z;
    const d = e0x * qx + e0y * qy + e0z * qz;
    const e = e1x * qx + e1y * qy + e1z * qz;
    const det = a * cc - b * b;
    let s = b * e - cc * d;
    let u = b * d - a * e;
    if (s + u <= det) {
      if (s < 0) {
        if (u < 0) {
          if (d < 0) {
            s = -d >= a ? 1 : -d / a;
            u = 0;
          } else {
            s = 0;
            u = e >= 0 ? 0 : -e >= cc ? 1 : -e / cc;
          }
        } else {
          s = 0;
          u = e >= 0 ? 0 : -e >= cc ? 1 : -e / cc;
        }
      } else if (u < 0) {
        s = d >= 0 ? 0 : -d >= a ? 1 : -d / a;
        u = 0;
      } else {
        const inv = 1 / det;
        s *= inv;
        u *= inv;
      }
    } else if (s < 0) {
      const t0 = b + d;
      const t1 = cc + e;
      if (t1 > t0) {
        const numer = t1 - t0;
        const denom = a - 2 * b + cc;
        s = numer >= denom ? 1 : numer / denom;
        u = 1 - s;
      } else {
        s = 0;
        u = t1 <= 0 ? 1 : e >= 0 ? 0 : -e / cc;
      }
    } else if (u < 0) {
      const t0 = b + e;
      const t1 = a + d;
      if (t1 > t0) {
        const numer = t1 - t0;
        const denom = a - 2 * b + cc;
        u = numer >= denom ? 1 : numer / denom;
        s = 1 - u;
      } else {
        s = t1 <= 0 ? 1 : e >= 0 ? 0 : -d / a;
        u = 0;
      }
    } else {
      const numer = cc + e - b - d;
      if (numer <= 0) s = 0;
      else {
        const denom = a - 2 * b + cc;
        s = numer >= denom ? 1 : numer / denom;
      }
      u = 1 - s;
    }
    const px = p[v1]! + s * e0x + u * e1x;
    const py = p[v1 + 1]! + s * e0y + u * e1y;
    const pz = p[v1 + 2]! + s * e0z + u * e1z;
    const ox = px - x;
    const oy = py - y;
    const oz = pz - z;
    const d2 = ox * ox + oy * oy + oz * oz;
    const tie =
      bestFace >= 0 &&
      d2 < best * (1 + TIE) &&
      Math.abs(ox * n[3 * f]! + oy * n[3 * f + 1]! + oz * n[3 * f + 2]!) >
        Math.abs(ox * n[3 * bestFace]! + oy * n[3 * bestFace + 1]! + oz * n[3 * bestFace + 2]!);
    if (d2 < best || tie) {
      best = d2;
      bestFace = f;
      bx = px;
      by = py;
      bz = pz;
    }
  }
  out[0] = bx;
  out[1] = by;
  out[2] = bz;
  // inside = (position - nearest) . normal < 0.
  return (x - bx) * n[3 * bestFace]! + (y - by) * n[3 * bestFace + 1]! + (z - bz) * n[3 * bestFace + 2]! < 0;
}
