// The body's shadow on the floor, drawn as the bones themselves flattened onto the floor plane along the key
// light's direction (a planar projected shadow): exact for a directional light and a flat floor, one draw of
// the bones' triangles and only the shadow's own pixels. A shadow map cost a depth pass of the body plus a
// lookup in every pixel of the bones and of the floor patch under them: in SwiftShader about 8 ms of CPU a
// frame with three.js's PCF filter, 5 with one lookup a pixel; this about 2. The stencil keeps overlapping
// triangles from darkening a pixel twice. It casts no shadow on the bones themselves.
import * as THREE from 'three';

const VERTEX = /* glsl */ `
uniform vec3 toLight;
uniform float floorY;
void main() {
  vec4 world = modelMatrix * vec4(position, 1.0);
  // Along the light's rays, away from the light, down to the floor (points under it stay where they are).
  float t = max(world.y - floorY, 0.0) / toLight.y;
  world.xyz -= toLight * t;
  world.y = floorY;
  gl_Position = projectionMatrix * viewMatrix * world;
}`;

const FRAGMENT = /* glsl */ `
uniform float opacity;
void main() {
  gl_FragColor = vec4(0.0, 0.0, 0.0, opacity);
}`;

/** Floor darkening under the shadow (0..1). */
const SHADOW_OPACITY = 0.35;
/** Drawn after the grid (-2) and before the bones (0), halos (1) and muscles (2). */
const SHADOW_ORDER = -1;

export class PlanarShadow {
  readonly material: THREE.ShaderMaterial;

  /** @param toLight direction from the scene toward the light (y > 0) */
  constructor(toLight: THREE.Vector3) {
    this.material = new THREE.ShaderMaterial({
      vertexShader: VERTEX,
      fragmentShader: FRAGMENT,
      uniforms: {
        toLight: { value: toLight.clone().normalize() },
        floorY: { value: 0 },
        opacity: { value: SHADOW_OPACITY },
      },
      // Blended, yet drawn among the opaque objects in renderOrder (three.js draws `transparent` ones last).
      blending: THREE.CustomBlending,
      blendSrc: THREE.SrcAlphaFactor,
      blendDst: THREE.OneMinusSrcAlphaFactor,
      depthWrite: false,
      // Each floor pixel darkened once: the first triangle over it marks it in the stencil buffer.
      stencilWrite: true,
      stencilRef: 1,
      stencilFunc: THREE.NotEqualStencilFunc,
      stencilZPass: THREE.ReplaceStencilOp,
    });
  }

  set floorY(y: number) {
    this.material.uniforms.floorY!.value = y;
  }

  /** A mesh drawing the shadow of `geometry` (shared, so it follows the caster's vertices). */
  caster(geometry: THREE.BufferGeometry): THREE.Mesh {
    const mesh = new THREE.Mesh(geometry, this.material);
    mesh.frustumCulled = false;
    mesh.renderOrder = SHADOW_ORDER;
    return mesh;
  }

  dispose(): void {
    this.material.dispose();
  }
}
