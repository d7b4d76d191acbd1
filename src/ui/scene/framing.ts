// Framing a box in a perspective view: the camera distance at which the whole box fits, whatever the aspect, in
// the whole view or in the part that buttons over its edges leave free.
import * as THREE from 'three';

/**
 * The camera's distance (along `back`, unit, towards the camera, from its target) and target at which every corner
 * of `box` is in the part of the view between the shares `top` and `bottom` of its height (what buttons over the
 * view's edges leave free; 0 and 0: the whole view), with `margin` to spare (that part's height, and the view's
 * width, = margin x the box's), the box's centre at that part's centre, for a camera with vertical field of view
 * `fov` (degrees), width / height `aspect` and `up` (world). A corner at x across from the centre and z towards the
 * camera is in view from distance d when |x| <= tanX (d - z), tanX = tan(fov / 2) aspect / margin. With the
 * target lifted by s along the screen's up (u), the part's centre c = bottom - top in normalised device
 * coordinates and s = -c d tan(fov / 2), a corner at (x, y, z) from the box's centre (right, u, back) lands at
 * y_ndc - c = (y + c z tan(fov / 2)) / ((d - z) tan(fov / 2)): in the part when that is within
 * (1 - top - bottom) / margin. At least `near`.
 */
export function framing(
  box: THREE.Box3,
  back: THREE.Vector3,
  up: THREE.Vector3,
  fov: number,
  aspect: number,
  margin: number,
  near: number,
  top: number,
  bottom: number,
): { distance: number; target: THREE.Vector3 } {
  const centre = box.getCenter(new THREE.Vector3());
  const right = new THREE.Vector3().crossVectors(up, back).normalize();
  const upOnScreen = new THREE.Vector3().crossVectors(back, right);
  const tan = Math.tan(THREE.MathUtils.degToRad(fov / 2));
  const c = bottom - top;
  const tanY = (tan * (1 - top - bottom)) / margin;
  const tanX = (tan * aspect) / margin;
  let distance = near;
  const corner = new THREE.Vector3();
  for (let k = 0; k < 8; k++) {
    corner.set(k & 1 ? box.max.x : box.min.x, k & 2 ? box.max.y : box.min.y, k & 4 ? box.max.z : box.min.z);
    corner.sub(centre);
    const z = corner.dot(back);
    distance = Math.max(
      distance,
      z + Math.abs(corner.dot(right)) / tanX,
      z + Math.abs(corner.dot(upOnScreen) + c * z * tan) / tanY,
    );
  }
  return { distance, target: centre.addScaledVector(upOnScreen, -c * distance * tan) };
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
