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
  private readonly hull: number[] = [];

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
    const corners: [number, number][] = [];
    for (let f = 0; f < 2; f++) {
      if (record[at + B_SHARES + f]! <= 0) continue;
      for (let i = 0; i < 4; i++) {
        const a = at + B_SOLES + 12 * f + 3 * i;
        const b = at + B_SOLES + 12 * f + 3 * ((i + 1) % 4);
        s.set([record[a]!, y, record[a + 2]!, record[b]!, y, record[b + 2]!], n);
        n += 6;
        corners.push([record[a]!, record[a + 2]!]);
      }
    }
    const hull = convexHull(corners, this.hull);
    for (let i = 0; i < hull.length && corners.length > 4; i++) {
      const p = corners[hull[i]!]!;
      const q = corners[hull[(i + 1) % hull.length]!]!;
      s.set([p[0], y, p[1], q[0], y, q[1]], n);
      n += 6;
    }
    this.support.geometry.setDrawRange(0, n / 3);
    this.support.geometry.attributes.position!.needsUpdate = true;
    // The COM: a cross on the floor under it and a small upright cross at it. (A plumb line from the floor up to
    // it cost SwiftShader about a second a frame: measured with scripts/bench-app.ts, 0.8 fps against 58.)
    const cx = record[at + B_COM]!;
    const cy = record[at + B_COM + 1]!;
    const cz = record[at + B_COM + 2]!;
    // biome-ignore format: one segment a line
    this.comPositions.set([
      cx - CROSS, y, cz, cx + CROSS, y, cz,
      cx, y, cz - CROSS, cx, y, cz + CROSS,
      cx - CROSS, cy, cz, cx + CROSS, cy, cz,
      cx, cy - CROSS, cz, cx, cy + CROSS, cz,
    ]);
    this.com.geometry.attributes.position!.needsUpdate = true;
    // The centre of pressure: a diagonal cross.
    const px = record[at + B_COP]!;
    const pz = record[at + B_COP + 2]!;
    this.copPositions.set([
      px - CROSS,
      y,
      pz - CROSS,
      px + CROSS,
      y,
      pz + CROSS,
      px - CROSS,
      y,
      pz + CROSS,
      px + CROSS,
      y,
      pz - CROSS,
    ]);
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
  const material = new THREE.LineBasicMaterial({ color: colour, depthTest: false, transparent: true });
  const l = new THREE.LineSegments(geometry, material);
  l.renderOrder = ORDER;
  l.frustumCulled = false;
  return l;
}

/** Indices of the convex hull of the points, counter-clockwise (Andrew's monotone chain), into `out`. */
export function convexHull(points: readonly (readonly [number, number])[], out: number[]): number[] {
  out.length = 0;
  const order = points
    .map((_, i) => i)
    .sort((a, b) => points[a]![0] - points[b]![0] || points[a]![1] - points[b]![1]);
  if (order.length < 3) {
    out.push(...order);
    return out;
  }
  const cross = (o: number, a: number, b: number) => {
    const [ox, oz] = points[o]!;
    const [ax, az] = points[a]!;
    const [bx, bz] = points[b]!;
    return (ax - ox) * (bz - oz) - (az - oz) * (bx - ox);
  };
  const lower: number[] = [];
  for (const i of order) {
    while (lower.length >= 2 && cross(lower[lower.length - 2]!, lower[lower.length - 1]!, i) <= 0)
      lower.pop();
    lower.push(i);
  }
  const upper: number[] = [];
  for (let k = order.length - 1; k >= 0; k--) {
    const i = order[k]!;
    while (upper.length >= 2 && cross(upper[upper.length - 2]!, upper[upper.length - 1]!, i) <= 0)
      upper.pop();
    upper.push(i);
  }
  out.push(...lower.slice(0, -1), ...upper.slice(0, -1));
  return out;
}
