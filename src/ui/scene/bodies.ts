// The bodies drawn as one shaded mesh: the simple view's capsules (from the worker's layout, thinner than the
// contact shapes so the muscles running along them stay visible) or the bones (bones.ts). One mesh, one draw
// call: each frame the bodies' transforms move
// the vertices here, on the CPU (under a thousand vertices, a small fraction of a millisecond). In SwiftShader a
// mesh per shape (13 draws) measured about 8 ms a synchronised frame, one mesh with the same shapes about 4.
import * as THREE from 'three';
import { BODY_STRIDE, type SegmentShape, type SimLayout } from '../../host/protocol.ts';
import type { PlanarShadow } from './planarShadow.ts';
import { type SceneLights, vertexLitMaterial } from './vertexLit.ts';

/** Drawn radius / contact radius for capsules and balls (drawn inside the contact envelope). */
const CAPSULE_SCALE = 0.45;
/** Drawn box half-extents / contact half-extents, for the feet. */
const FOOT_SCALE = 0.7;
const BONE_COLOUR = 0xe6dccb;
/** The target pose's ghost: a pale blue, see-through, so the body shows inside it. */
const GHOST_COLOUR = 0x7fb2ff;
const GHOST_OPACITY = 0.28;
/** Tessellation: capsule cap rings and sides, sphere sides and rings (smooth enough under per-pixel shading). */
const CAPSULE_CAP_SEGMENTS = 2;
const CAPSULE_RADIAL_SEGMENTS = 8;
const SPHERE_WIDTH_SEGMENTS = 10;
const SPHERE_HEIGHT_SEGMENTS = 6;
/**
 * A ball that only casts the shadow under the bones (a loaded model's, one a body): 8 x 4, 48 triangles against
 * 100. SwiftShader's cost follows the triangles: Rajagopal's 22 balls' shadow took 1.3 ms of the GPU process's CPU
 * a frame; its outline on the floor, a few pixels across, stays round.
 */
const CASTER_SPHERE_WIDTH_SEGMENTS = 8;
const CASTER_SPHERE_HEIGHT_SEGMENTS = 4;

const Y = new THREE.Vector3(0, 1, 0);

/** A shape's geometry in its body's frame; `caster`: for a shadow only (coarser balls). */
function shapeGeometry(shape: SegmentShape, caster: boolean): THREE.BufferGeometry {
  switch (shape.kind) {
    case 'capsule': {
      const from = new THREE.Vector3(...shape.from);
      const to = new THREE.Vector3(...shape.to);
      const axis = to.clone().sub(from);
      // The bone runs the contact capsule's whole axis, with caps of its own (thinner) radius.
      const g = new THREE.CapsuleGeometry(
        shape.radius * CAPSULE_SCALE,
        axis.length(),
        CAPSULE_CAP_SEGMENTS,
        CAPSULE_RADIAL_SEGMENTS,
      );
      const q = new THREE.Quaternion();
      if (axis.lengthSq() > 0) q.setFromUnitVectors(Y, axis.normalize());
      const centre = from.add(to).multiplyScalar(0.5);
      return g.applyMatrix4(new THREE.Matrix4().compose(centre, q, new THREE.Vector3(1, 1, 1)));
    }
    case 'box': {
      const [x, y, z] = shape.halfExtents;
      const g = new THREE.BoxGeometry(2 * x * FOOT_SCALE, 2 * y * FOOT_SCALE, 2 * z * FOOT_SCALE);
      return g.translate(...shape.center);
    }
    case 'ball':
      return new THREE.SphereGeometry(
        shape.radius * CAPSULE_SCALE,
        caster ? CASTER_SPHERE_WIDTH_SEGMENTS : SPHERE_WIDTH_SEGMENTS,
        caster ? CASTER_SPHERE_HEIGHT_SEGMENTS : SPHERE_HEIGHT_SEGMENTS,
      ).translate(...shape.center);
  }
}

/** Every body's shapes in one vertex list: body-frame positions and normals, and each body's vertex range. */
export interface BodyGeometry {
  readonly positions: Float32Array;
  readonly normals: Float32Array;
  readonly index: Uint32Array;
  /** Body b's vertices are first[b] .. first[b + 1] - 1. */
  readonly first: Uint32Array;
}

/** The layout's shapes as drawn; `caster`: as a shadow caster that is not drawn itself (coarser balls). */
export function capsuleGeometry(layout: SimLayout, caster = false): BodyGeometry {
  const parts: { body: number; geometry: THREE.BufferGeometry }[] = [];
  layout.bodies.forEach((body, b) => {
    for (const shape of body.shapes) parts.push({ body: b, geometry: shapeGeometry(shape, caster) });
  });
  const vertices = parts.reduce((n, p) => n + p.geometry.getAttribute('position').count, 0);
  const indices = parts.reduce((n, p) => n + (p.geometry.getIndex()?.count ?? 0), 0);
  const positions = new Float32Array(3 * vertices);
  const normals = new Float32Array(3 * vertices);
  const index = new Uint32Array(indices);
  const first = new Uint32Array(layout.bodies.length + 1);
  let v = 0;
  let i = 0;
  for (let b = 0; b < layout.bodies.length; b++) {
    first[b] = v;
    for (const p of parts) {
      if (p.body !== b) continue;
      const pos = p.geometry.getAttribute('position');
      positions.set(pos.array as Float32Array, 3 * v);
      normals.set(p.geometry.getAttribute('normal').array as Float32Array, 3 * v);
      const idx = p.geometry.getIndex()!;
      for (let k = 0; k < idx.count; k++) index[i++] = v + idx.getX(k);
      v += pos.count;
      p.geometry.dispose();
    }
  }
  first[layout.bodies.length] = v;
  return { positions, normals, index, first };
}

/**
 * World positions and normals of a body geometry for a frame's bodies (BODY_STRIDE floats a body: position, then
 * the unit quaternion x, y, z, w).
 */
export function poseBodyGeometry(
  geometry: BodyGeometry,
  bodies: ArrayLike<number>,
  positions: Float32Array,
  normals: Float32Array,
): void {
  const lp = geometry.positions;
  const ln = geometry.normals;
  for (let b = 0; b + 1 < geometry.first.length; b++) {
    const o = BODY_STRIDE * b;
    const tx = bodies[o]!;
    const ty = bodies[o + 1]!;
    const tz = bodies[o + 2]!;
    const x = bodies[o + 3]!;
    const y = bodies[o + 4]!;
    const z = bodies[o + 5]!;
    const w = bodies[o + 6]!;
    // The quaternion's rotation matrix, row by row.
    const m00 = 1 - 2 * (y * y + z * z);
    const m01 = 2 * (x * y - z * w);
    const m02 = 2 * (x * z + y * w);
    const m10 = 2 * (x * y + z * w);
    const m11 = 1 - 2 * (x * x + z * z);
    const m12 = 2 * (y * z - x * w);
    const m20 = 2 * (x * z - y * w);
    const m21 = 2 * (y * z + x * w);
    const m22 = 1 - 2 * (x * x + y * y);
    for (let k = 3 * geometry.first[b]!; k < 3 * geometry.first[b + 1]!; k += 3) {
      const px = lp[k]!;
      const py = lp[k + 1]!;
      const pz = lp[k + 2]!;
      positions[k] = m00 * px + m01 * py + m02 * pz + tx;
      positions[k + 1] = m10 * px + m11 * py + m12 * pz + ty;
      positions[k + 2] = m20 * px + m21 * py + m22 * pz + tz;
      const nx = ln[k]!;
      const ny = ln[k + 1]!;
      const nz = ln[k + 2]!;
      normals[k] = m00 * nx + m01 * ny + m02 * nz;
      normals[k + 1] = m10 * nx + m11 * ny + m12 * nz;
      normals[k + 2] = m20 * nx + m21 * ny + m22 * nz;
    }
  }
}

export class BodyMeshes {
  readonly root = new THREE.Group();
  readonly mesh: THREE.Mesh;
  private readonly body: BodyGeometry;
  private position!: THREE.BufferAttribute;
  private normal!: THREE.BufferAttribute;
  private readonly material: THREE.Material;
  private readonly shadow: THREE.Mesh | null;
  /** position and normal, the attributes each update rewrites. */
  private posed!: readonly THREE.BufferAttribute[];

  /**
   * @param lights software rendering: diffuse shading per vertex under these lights; null: physically based.
   * @param shadow casts its shadow on the floor with this (none for the ghost).
   * @param ghost a translucent copy (the pose controller's target pose).
   * @param geometry what is drawn on the bodies: the capsules of the layout's shapes unless given (bones.ts).
   */
  constructor(
    layout: SimLayout,
    lights: SceneLights | null,
    shadow: PlanarShadow | null,
    ghost = false,
    geometry: BodyGeometry | null = null,
  ) {
    this.material = ghost
      ? new THREE.MeshBasicMaterial({
          color: GHOST_COLOUR,
          transparent: true,
          opacity: GHOST_OPACITY,
          depthWrite: false,
        })
      : lights
        ? vertexLitMaterial(lights)
        : new THREE.MeshStandardMaterial({ vertexColors: true, roughness: 0.75, metalness: 0 });
    this.body = geometry ?? capsuleGeometry(layout);
    this.mesh = new THREE.Mesh(this.geometry(null, 0), this.material);
    this.mesh.name = 'bodies';
    // The vertices move every frame: bounds computed once would cull the body wrongly.
    this.mesh.frustumCulled = false;
    this.root.add(this.mesh);
    // The shadow shares the bodies' vertices: posing them moves it too.
    this.shadow = shadow ? shadow.caster(this.mesh.geometry) : null;
    if (this.shadow) this.root.add(this.shadow);
  }

  /** The bodies' vertices (posed later) and after them a fixture's (world space, drawn as they are). */
  private geometry(
    fixture: THREE.BufferGeometry | null,
    colour: THREE.ColorRepresentation,
  ): THREE.BufferGeometry {
    const n = this.body.positions.length / 3;
    const m = fixture ? fixture.getAttribute('position').count : 0;
    const positions = new Float32Array(3 * (n + m));
    const normals = new Float32Array(3 * (n + m));
    const colours = new Float32Array(3 * (n + m));
    positions.set(this.body.positions);
    normals.set(this.body.normals);
    const bone = new THREE.Color(BONE_COLOUR);
    const other = new THREE.Color(colour);
    for (let v = 0; v < n + m; v++) (v < n ? bone : other).toArray(colours, 3 * v);
    let index: Uint32Array = this.body.index;
    if (fixture) {
      positions.set(fixture.getAttribute('position').array as Float32Array, 3 * n);
      normals.set(fixture.getAttribute('normal').array as Float32Array, 3 * n);
      const fi = fixture.getIndex()!;
      index = new Uint32Array(this.body.index.length + fi.count);
      index.set(this.body.index);
      for (let k = 0; k < fi.count; k++) index[this.body.index.length + k] = n + fi.getX(k);
    }
    const geometry = new THREE.BufferGeometry();
    this.position = new THREE.BufferAttribute(positions, 3).setUsage(THREE.DynamicDrawUsage);
    this.normal = new THREE.BufferAttribute(normals, 3).setUsage(THREE.DynamicDrawUsage);
    this.posed = [this.position, this.normal];
    geometry.setAttribute('position', this.position);
    geometry.setAttribute('normal', this.normal);
    geometry.setAttribute('color', new THREE.BufferAttribute(colours, 3));
    geometry.setIndex(new THREE.BufferAttribute(index, 1));
    return geometry;
  }

  /**
   * A still fixture (the bench, world space) drawn in the same mesh as the bodies, in its own colour, with its
   * shadow: one draw call for both (each draw call of its own measured about a millisecond in SwiftShader).
   * null removes it.
   */
  setFixture(fixture: THREE.BufferGeometry | null, colour: THREE.ColorRepresentation = 0): void {
    const old = this.mesh.geometry;
    const posed = this.position.array as Float32Array;
    const posedNormals = this.normal.array as Float32Array;
    this.mesh.geometry = this.geometry(fixture, colour);
    if (this.shadow) this.shadow.geometry = this.mesh.geometry;
    // Keep the bodies where the last update put them.
    const n = this.body.positions.length;
    (this.position.array as Float32Array).set(posed.subarray(0, n));
    (this.normal.array as Float32Array).set(posedNormals.subarray(0, n));
    old.dispose();
  }

  update(bodies: Float32Array): void {
    poseBodyGeometry(
      this.body,
      bodies,
      this.position.array as Float32Array,
      this.normal.array as Float32Array,
    );
    const n = this.body.positions.length;
    for (const a of this.posed) {
      a.clearUpdateRanges();
      a.addUpdateRange(0, n);
      a.needsUpdate = true;
    }
  }

  /** World-space bounding box of the bodies (at the last update), without the fixture. */
  bounds(out = new THREE.Box3()): THREE.Box3 {
    out.makeEmpty();
    const p = this.position.array as Float32Array;
    const v = new THREE.Vector3();
    for (let k = 0; k < this.body.positions.length; k += 3) out.expandByPoint(v.fromArray(p, k));
    return out;
  }

  dispose(): void {
    this.mesh.geometry.dispose();
    this.material.dispose();
    this.root.removeFromParent();
  }
}
