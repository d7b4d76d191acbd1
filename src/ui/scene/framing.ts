// Framing a box in a perspective view: the camera distance at which the whole box fits, whatever the aspect.
import * as THREE from 'three';

/**
 * The distance from the box's centre along `back` (unit, towards the camera) at which every corner of `box` is in
 * view with `margin` to spare (view height, and width, = margin x the box's), for a camera with vertical field of
 * view `fov` (degrees), width / height `aspect` and `up` (world). A corner at (x, y) across and z towards the camera
 * from the centre is in view from distance d when |x| <= tanX (d - z) and |y| <= tanY (d - z). At least `near`.
 */
export function framingDistance(
  box: THREE.Box3,
  back: THREE.Vector3,
  up: THREE.Vector3,
  fov: number,
  aspect: number,
  margin: number,
  near: number,
): number {
  const centre = box.getCenter(new THREE.Vector3());
  const right = new THREE.Vector3().crossVectors(up, back).normalize();
  const upOnScreen = new THREE.Vector3().crossVectors(back, right);
  const tanY = Math.tan(THREE.MathUtils.degToRad(fov / 2)) / margin;
  const tanX = tanY * aspect;
  let distance = near;
  const corner = new THREE.Vector3();
  for (let k = 0; k < 8; k++) {
    corner.set(k & 1 ? box.max.x : box.min.x, k & 2 ? box.max.y : box.min.y, k & 4 ? box.max.z : box.min.z);
    corner.sub(centre);
    const z = corner.dot(back);
    distance = Math.max(
      distance,
      z + Math.abs(corner.dot(right)) / tanX,
      z + Math.abs(corner.dot(upOnScreen)) / tanY,
    );
  }
  return distance;
}

/**
 * Grows `framed` (the box a view frames) to take in `seen` (what is drawn now) where `seen` reaches past it by more
 * than `slack` times framed's size along an axis (so a body swinging back and forth within the framing, or a
 * rounding's worth past it, moves no camera). Returns whether it grew; an empty `seen` grows nothing.
 */
export function growFraming(framed: THREE.Box3, seen: THREE.Box3, slack: number): boolean {
  if (seen.isEmpty()) return false;
  if (framed.isEmpty()) {
    framed.copy(seen);
    return true;
  }
  const axes = ['x', 'y', 'z'] as const;
  const past = axes.some((a) => {
    const room = slack * (framed.max[a] - framed.min[a]);
    return seen.min[a] < framed.min[a] - room || seen.max[a] > framed.max[a] + room;
  });
  if (past) framed.union(seen);
  return past;
}
