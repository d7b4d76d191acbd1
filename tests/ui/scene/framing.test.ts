// The framing: the whole box in view (or in the part that buttons over the view's edges leave free), with the
// margin, and no farther than needed, at any aspect.
import fc from 'fast-check';
import * as THREE from 'three';
import { describe, expect, it } from 'vitest';
import { framing, growFraming } from '../../../src/ui/scene/framing.ts';

const MARGIN = 1.15;

/** The box's corners in normalised device coordinates from a camera placed as the framing places it. */
function cornersOnScreen(
  box: THREE.Box3,
  back: THREE.Vector3,
  fov: number,
  aspect: number,
  top = 0,
  bottom = 0,
): THREE.Vector3[] {
  const camera = new THREE.PerspectiveCamera(fov, aspect, 0.05, 100);
  const { distance, target } = framing(box, back, camera.up, fov, aspect, MARGIN, camera.near, top, bottom);
  camera.position.copy(target).addScaledVector(back, distance);
  camera.lookAt(target);
  camera.updateMatrixWorld();
  const out: THREE.Vector3[] = [];
  for (let k = 0; k < 8; k++) {
    out.push(
      new THREE.Vector3(
        k & 1 ? box.max.x : box.min.x,
        k & 2 ? box.max.y : box.min.y,
        k & 4 ? box.max.z : box.min.z,
      ).project(camera),
    );
  }
  return out;
}

describe('framing', () => {
  it('a standing body (0.6 x 1.8 x 0.5 m) seen from the front right, on a desktop and a portrait phone', () => {
    const box = new THREE.Box3(new THREE.Vector3(-0.3, 0, -0.25), new THREE.Vector3(0.3, 1.8, 0.25));
    const back = new THREE.Vector3(2.6, 0.75, 2.4).normalize();
    for (const aspect of [940 / 412, 390 / 560]) {
      const ndc = cornersOnScreen(box, back, 35, aspect);
      const top = Math.max(...ndc.map((p) => p.y));
      const bottom = Math.min(...ndc.map((p) => p.y));
      // Inside the view with the margin; the box's height fills at least half of it.
      for (const p of ndc) {
        expect(Math.abs(p.x)).toBeLessThanOrEqual(1 / MARGIN + 1e-9);
        expect(Math.abs(p.y)).toBeLessThanOrEqual(1 / MARGIN + 1e-9);
      }
      expect((top - bottom) / 2).toBeGreaterThan(0.5);
    }
  });
});

describe('framing below and above buttons over the view', () => {
  it('any box from any direction at any aspect, the whole view or one covered at its edges: every corner in the free part with the margin, one on it', () => {
    const v = fc.double({ min: -1, max: 1, noNaN: true });
    // 0 (the whole view) as often as a covered edge.
    const share = fc.oneof(fc.constant(0), fc.double({ min: 0, max: 0.25, noNaN: true }));
    fc.assert(
      fc.property(
        fc.tuple(v, v, v),
        fc.tuple(
          fc.double({ min: 0.05, max: 2, noNaN: true }),
          fc.double({ min: 0.05, max: 2, noNaN: true }),
          fc.double({ min: 0.05, max: 2, noNaN: true }),
        ),
        fc.tuple(v, fc.double({ min: -0.9, max: 0.9, noNaN: true }), v),
        fc.double({ min: 0.3, max: 4, noNaN: true }),
        share,
        share,
        (min, size, dir, aspect, top, bottom) => {
          const back = new THREE.Vector3(dir[0], dir[1], dir[2]);
          fc.pre(Math.hypot(back.x, back.z) > 0.2);
          back.normalize();
          const box = new THREE.Box3(
            new THREE.Vector3(...min),
            new THREE.Vector3(min[0] + size[0], min[1] + size[1], min[2] + size[2]),
          );
          const ndc = cornersOnScreen(box, back, 35, aspect, top, bottom);
          // The free part, in normalised device coordinates: its centre and half-height.
          const centre = bottom - top;
          const half = 1 - top - bottom;
          const edge = Math.max(...ndc.map((p) => Math.max(Math.abs(p.x), Math.abs(p.y - centre) / half)));
          expect(edge).toBeLessThanOrEqual(1 / MARGIN + 1e-9);
          expect(edge).toBeGreaterThan(1 / MARGIN - 1e-9);
        },
      ),
    );
  });

  it("a standing body on a phone under the motion bar's 35 px of a 550 px view: below it, as tall as the free part allows", () => {
    const box = new THREE.Box3(new THREE.Vector3(-0.3, 0, -0.25), new THREE.Vector3(0.3, 1.8, 0.25));
    const back = new THREE.Vector3(2.6, 0.75, 2.4).normalize();
    const top = 35 / 550;
    const ndc = cornersOnScreen(box, back, 35, 390 / 550, top, 0);
    const highest = Math.max(...ndc.map((p) => p.y));
    const lowest = Math.min(...ndc.map((p) => p.y));
    // The bar's bottom edge is at 1 - 2 top in normalised device coordinates.
    expect(highest).toBeLessThan(1 - 2 * top);
    expect(lowest).toBeGreaterThan(-1);
    expect((highest - lowest) / 2).toBeGreaterThan(0.5);
  });
});

describe('growFraming', () => {
  const box = (min: [number, number, number], max: [number, number, number]) =>
    new THREE.Box3(new THREE.Vector3(...min), new THREE.Vector3(...max));

  it('keeps the framing while the drawn bodies stay within it, or within the slack past it', () => {
    const framed = box([0, 0, 0], [1, 2, 1]);
    expect(growFraming(framed, box([0.2, 0.5, 0.1], [0.9, 1.9, 0.8]), 0.05)).toBe(false);
    // 4 cm past x's 1 m: within 5% of it.
    expect(growFraming(framed, box([0.2, 0.5, 0.1], [1.04, 1.9, 0.8]), 0.05)).toBe(false);
    expect(framed.equals(box([0, 0, 0], [1, 2, 1]))).toBe(true);
    expect(growFraming(framed, new THREE.Box3(), 0.05)).toBe(false);
  });

  it('grows to the union once a body swings out past the slack (a pendulum released), and an empty framing to what is seen', () => {
    const framed = box([0, 0, 0], [1, 2, 1]);
    expect(growFraming(framed, box([-0.3, 0.5, 0.1], [0.5, 1.9, 0.8]), 0.05)).toBe(true);
    expect(framed.equals(box([-0.3, 0, 0], [1, 2, 1]))).toBe(true);
    // Below, on the other axis.
    expect(growFraming(framed, box([0, -0.2, 0], [1, 1, 1]), 0.05)).toBe(true);
    expect(framed.min.y).toBe(-0.2);
    const empty = new THREE.Box3();
    expect(growFraming(empty, box([1, 1, 1], [2, 2, 2]), 0.05)).toBe(true);
    expect(empty.equals(box([1, 1, 1], [2, 2, 2]))).toBe(true);
  });
});
