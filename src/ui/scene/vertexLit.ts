// Diffuse (Lambert) shading evaluated per vertex, for software rendering: the same hemisphere and key light as
// the scene's, the same BRDF as three.js's MeshLambertMaterial (albedo / pi times the irradiance), but the
// fragment shader only writes the interpolated colour. three.js's Lambert shades every pixel with its full light
// loop; in SwiftShader that made a bone or bench pixel several times as dear as a flat one. Bones are thin
// (a dozen pixels across): lit at their vertices they look the same.
import * as THREE from 'three';

export interface SceneLights {
  readonly sky: THREE.Color;
  readonly ground: THREE.Color;
  readonly hemisphereIntensity: number;
  /** Toward the key light (world). */
  readonly toKey: THREE.Vector3;
  readonly keyColour: THREE.Color;
  readonly keyIntensity: number;
}

const VERTEX = /* glsl */ `
uniform vec3 sky;
uniform vec3 ground;
uniform vec3 toKey;
uniform vec3 key;
varying vec3 vColour;
void main() {
  vec3 n = normalize(mat3(modelMatrix) * normal);
  // three.js's HemisphereLight irradiance and a directional light's, times the Lambert BRDF (albedo / pi).
  vec3 irradiance = mix(ground, sky, 0.5 * n.y + 0.5) + key * max(dot(n, toKey), 0.0);
  vColour = color * irradiance / 3.141592653589793;
  gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);
}`;

const FRAGMENT = /* glsl */ `
varying vec3 vColour;
void main() {
  gl_FragColor = vec4(vColour, 1.0);
  #include <tonemapping_fragment>
  #include <colorspace_fragment>
}`;

/** The albedo is the geometry's `color` attribute (one colour a vertex). */
export function vertexLitMaterial(lights: SceneLights): THREE.ShaderMaterial {
  return new THREE.ShaderMaterial({
    vertexShader: VERTEX,
    fragmentShader: FRAGMENT,
    vertexColors: true,
    uniforms: {
      sky: { value: lights.sky.clone().multiplyScalar(lights.hemisphereIntensity) },
      ground: { value: lights.ground.clone().multiplyScalar(lights.hemisphereIntensity) },
      toKey: { value: lights.toKey.clone().normalize() },
      key: { value: lights.keyColour.clone().multiplyScalar(lights.keyIntensity) },
    },
  });
}
