// What the standing controller balances, drawn on the floor: the soles in contact (the support polygon: their
// outlines and the convex hull around them), the centre of mass (a cross on the floor under it and one at it),
// and the centre of pressure of the ground force the controller asks for. Lines and points only (cheap in
// software rendering); the colours differ in hue and brightness, so they read without colour vision too.
import * as THREE from 'three';
import { B_COM, B_COP, B_SHARES, B_SOLES } from '../../host/protocol.ts';

/** Light sky blue (COM), orange (centre of pressure), pale grey (support). */
const COM_COLOUR = 0x7fd3ff;
const COP_COLOUR = 0xff9a3c;
const SUPPORT_COLOUR = 0xc8ccd4;
/** m: lifted a hair above the floor so the lines are not hidden by the grid. */
const LIFT = 0.002;
/** m: the half size of the cross at the centre of pressure and of the COM's floor mark. */
const CROSS = 0.025;
/** m: a sphere round the scene, the lines' bounds for three.js's sorting. */
const BOUNDS = 100;
/** Drawn after the shadow and the grid, before the bones. */
const ORDER = -0.5;

export class BalanceMarkers {
  readonly root = new THREE.Group();
  private readonly support: THREE.LineSegments;
  private readonly com: THREE.LineSegments;
  private readonly cop: THREE.LineSegments;
  private readonly supportPositions = new Float32Array(3 * 2 * (8 + 8));
  private readonly comPositions = new Float32Array(3 * 2 * 4);
  private readonly copPositions = new Float32Array(3 * 2 * 2);
  /** The supporting soles' corners on the floor (x, z), and scratch for their hull: nothing allocated a frame. */
  private readonly xs = new Float64Array(8);
  private readonly zs = new Float64Array(8);
  private readonly order = new Int32Array(8);
  private readonly hull = new Int32Array(16);

  constructor() {
    this.support = lines(this.supportPositions, SUPPORT_COLOUR);
    this.com = lines(this.comPositions, COM_COLOUR);
    this.cop = lines(this.copPositions, COP_COLOUR);
    this.root.add(this.support, this.com, this.cop);
    this.root.visible = false;
  }

  /** Draws a frame's balance record (FrameBuffers.balance) on the floor at height floorY. */
  update(record: Float32Array, floorY: number): void {
    const at = 0;
    this.root.visible = true;
    const y = floorY + LIFT;
    // The soles in contact (share > 0), each as its four edges, and the hull around the supporting corners.
    const s = this.supportPositions;
    let n = 0;
    let corners = 0;
    for (let f = 0; f < 2; f++) {
      if (record[at + B_SHARES + f]! <= 0) continue;
      for (let i = 0; i < 4; i++) {
        const a = at + B_SOLES + 12 * f + 3 * i;
        const b = at + B_SOLES + 12 * f + 3 * ((i + 1) % 4);
        n = segment(s, n, record[a]!, y, record[a + 2]!, record[b]!, y, record[b + 2]!);
        this.xs[corners] = record[a]!;
        this.zs[corners] = record[a + 2]!;
        corners++;
      }
    }
    if (corners > 4) {
      const count = convexHull(this.xs, this.zs, corners, this.order, this.hull);
      for (let i = 0; i < count; i++) {
        const p = this.hull[i]!;
        const q = this.hull[(i + 1) % count]!;
        n = segment(s, n, this.xs[p]!, y, this.zs[p]!, this.xs[q]!, y, this.zs[q]!);
      }
    }
    this.support.geometry.setDrawRange(0, n / 3);
    this.support.geometry.attributes.position!.needsUpdate = true;
    // The COM: a cross on the floor under it and a small upright cross at it. (A plumb line from the floor up to
    // it cost SwiftShader about a second a frame: measured with scripts/bench-app.ts, 0.8 fps against 58.)
    const cx = record[at + B_COM]!;
    const cy = record[at + B_COM + 1]!;
    const cz = record[at + B_COM + 2]!;
    const c = this.comPositions;
    let k = segment(c, 0, cx - CROSS, y, cz, cx + CROSS, y, cz);
    k = segment(c, k, cx, y, cz - CROSS, cx, y, cz + CROSS);
    k = segment(c, k, cx - CROSS, cy, cz, cx + CROSS, cy, cz);
    segment(c, k, cx, cy - CROSS, cz, cx, cy + CROSS, cz);
    this.com.geometry.attributes.position!.needsUpdate = true;
    // The centre of pressure: a diagonal cross (none without a standing controller: NaN in the frame, never
    // written into the geometry, where three.js's bounds would turn NaN).
    const px = record[at + B_COP]!;
    const pz = record[at + B_COP + 2]!;
    this.cop.visible = Number.isFinite(px) && Number.isFinite(pz);
    if (!this.cop.visible) return;
    k = segment(this.copPositions, 0, px - CROSS, y, pz - CROSS, px + CROSS, y, pz + CROSS);
    segment(this.copPositions, k, px - CROSS, y, pz + CROSS, px + CROSS, y, pz - CROSS);
    this.cop.geometry.attributes.position!.needsUpdate = true;
  }

  /** Hides the markers (the pelvis is fixed, or the controller is off). */
  hide(): void {
    this.root.visible = false;
  }

  dispose(): void {
    for (const l of [this.support, this.com, this.cop]) {
      l.geometry.dispose();
      (l.material as THREE.Material).dispose();
    }
  }
}

function lines(positions: Float32Array, colour: number): THREE.LineSegments {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  // Positions change every frame: bounds given once (the floor's extent), never computed from them.
  geometry.boundingSphere = new THREE.Sphere(new THREE.Vector3(), BOUNDS);
  const material = new THREE.LineBasicMaterial({ color: colour, depthTest: false, transparent: true });
  const l = new THREE.LineSegments(geometry, material);
  l.renderOrder = ORDER;
  l.frustumCulled = false;
  return l;
}

/** Writes the segment (x0, y0, z0)-(x1, y1, z1) at `at` in `out`; returns the offset after it. */
function segment(
  out: Float32Array,
  at: number,
  x0: number,
  y0: number,
  z0: number,
  x1: number,
  y1: number,
  z1: number,
): number {
  out[at] = x0;
  out[at + 1] = y0;
  out[at + 2] = z0;
  out[at + 3] = x1;
  out[at + 4] = y1;
  out[at + 5] = z1;
  return at + 6;
}

/**
 * The convex hull of the first n points (xs[i], zs[i]), counter-clockwise (Andrew's monotone chain): its point
 * indices into `out` (room for 2n), their count returned. `order` (room for n) is scratch; nothing is allocated.
 */
export function convexHull(
  xs: ArrayLike<number>,
  zs: ArrayLike<number>,
  n: number,
  order: Int32Array,
  out: Int32Array,
): number {
  for (let i = 0; i < n; i++) order[i] = i;
  // Insertion sort by x, then z: a handful of points.
  for (let i = 1; i < n; i++) {
    const v = order[i]!;
    let j = i - 1;
    while (j >= 0 && (xs[order[j]!]! > xs[v]! || (xs[order[j]!]! === xs[v]! && zs[order[j]!]! > zs[v]!))) {
      order[j + 1] = order[j]!;
      j--;
    }
    order[j + 1] = v;
  }
  if (n < 3) {
    for (let i = 0; i < n; i++) out[i] = order[i]!;
    return n;
  }
  const cross = (o: number, a: number, b: number) =>
    (xs[a]! - xs[o]!) * (zs[b]! - zs[o]!) - (zs[a]! - zs[o]!) * (xs[b]! - xs[o]!);
  let k = 0;
  for (let i = 0; i < n; i++) {
    const p = order[i]!;
    while (k >= 2 && cross(out[k - 2]!, out[k - 1]!, p) <= 0) k--;
    out[k++] = p;
  }
  for (let i = n - 2, lower = k + 1; i >= 0; i--) {
    const p = order[i]!;
    while (k >= lower && cross(out[k - 2]!, out[k - 1]!, p) <= 0) k--;
    out[k++] = p;
  }
  // The chain ends where it started.
  return k - 1;
}
