// The ragdoll's bodies as shaded bones: one group per body holding its shapes (from the worker's layout),
// thinner than the contact shapes so the muscles running along them stay visible.
import * as THREE from 'three';
import { BODY_STRIDE, type SegmentShape, type SimLayout } from '../../sim/protocol.ts';

/** Drawn radius / contact radius for capsules and balls (a bone inside its contact envelope). */
const BONE_SCALE = 0.45;
/** Drawn box half-extents / contact half-extents, for the feet. */
const FOOT_SCALE = 0.7;
const BONE_COLOUR = 0xe6dccb;
/** The target pose's ghost: a pale blue, see-through, so the body shows inside it. */
const GHOST_COLOUR = 0x7fb2ff;
const GHOST_OPACITY = 0.28;

const Y = new THREE.Vector3(0, 1, 0);

export class BodyMeshes {
  readonly root = new THREE.Group();
  private readonly groups: THREE.Group[] = [];
  private readonly material: THREE.Material;
  private readonly geometries: THREE.BufferGeometry[] = [];

  /**
   * @param cheap software rendering: Lambert shading instead of physically based.
   * @param ghost a translucent, unshadowed copy (the pose controller's target pose).
   */
  constructor(
    layout: SimLayout,
    cheap: boolean,
    private readonly ghost = false,
  ) {
    this.material = ghost
      ? new THREE.MeshBasicMaterial({
          color: GHOST_COLOUR,
          transparent: true,
          opacity: GHOST_OPACITY,
          depthWrite: false,
        })
      : cheap
        ? new THREE.MeshLambertMaterial({ color: BONE_COLOUR })
        : new THREE.MeshStandardMaterial({ color: BONE_COLOUR, roughness: 0.75, metalness: 0 });
    for (const body of layout.bodies) {
      const group = new THREE.Group();
      group.name = body.name;
      for (const shape of body.shapes) group.add(this.mesh(shape));
      this.root.add(group);
      this.groups.push(group);
    }
  }

  private mesh(shape: SegmentShape): THREE.Mesh {
    let geometry: THREE.BufferGeometry;
    const object = new THREE.Object3D();
    switch (shape.kind) {
      case 'capsule': {
        const from = new THREE.Vector3(...shape.from);
        const to = new THREE.Vector3(...shape.to);
        const axis = to.clone().sub(from);
        const r = shape.radius * BONE_SCALE;
        // The bone runs the contact capsule's whole axis, with caps of its own (thinner) radius.
        geometry = new THREE.CapsuleGeometry(r, axis.length(), 6, 16);
        object.position.copy(from).add(to).multiplyScalar(0.5);
        if (axis.lengthSq() > 0) object.quaternion.setFromUnitVectors(Y, axis.normalize());
        break;
      }
      case 'box': {
        const [x, y, z] = shape.halfExtents;
        geometry = new THREE.BoxGeometry(2 * x * FOOT_SCALE, 2 * y * FOOT_SCALE, 2 * z * FOOT_SCALE);
        object.position.set(...shape.center);
        break;
      }
      case 'ball':
        geometry = new THREE.SphereGeometry(shape.radius * BONE_SCALE, 20, 14);
        object.position.set(...shape.center);
        break;
    }
    this.geometries.push(geometry);
    const mesh = new THREE.Mesh(geometry, this.material);
    mesh.position.copy(object.position);
    mesh.quaternion.copy(object.quaternion);
    mesh.castShadow = !this.ghost;
    mesh.receiveShadow = !this.ghost;
    return mesh;
  }

  update(bodies: Float32Array): void {
    for (let i = 0; i < this.groups.length; i++) {
      const o = BODY_STRIDE * i;
      const g = this.groups[i]!;
      g.position.set(bodies[o]!, bodies[o + 1]!, bodies[o + 2]!);
      g.quaternion.set(bodies[o + 3]!, bodies[o + 4]!, bodies[o + 5]!, bodies[o + 6]!);
    }
  }

  /** World-space bounding box of what is drawn. */
  bounds(): THREE.Box3 {
    this.root.updateMatrixWorld(true);
    return new THREE.Box3().setFromObject(this.root);
  }

  dispose(): void {
    for (const g of this.geometries) g.dispose();
    this.material.dispose();
    this.root.removeFromParent();
  }
}
