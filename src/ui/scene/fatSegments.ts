// Wide line segments in one ordinary (not instanced) draw call: each segment is a quad of four vertices that the
// vertex shader spreads to a fixed width in drawing-buffer pixels, perpendicular to the segment on screen, and
// by half that width past each end (square caps, so the joints of a polyline close). three.js's LineSegments2
// draws one instance per segment; in SwiftShader (headless Chromium) the same 426 muscle segments cost about
// 12 ms of the GPU process's CPU a frame that way, about 3 this way (both measured in one page, load average 6).
import * as THREE from 'three';

const VERTEX = /* glsl */ `
uniform vec2 resolution;
uniform float halfWidth;
attribute vec3 other;
attribute vec2 corner;
attribute vec3 segmentColour;
varying vec3 vColour;
void main() {
  vColour = segmentColour;
  vec4 hereView = modelViewMatrix * vec4(position, 1.0);
  vec4 thereView = modelViewMatrix * vec4(other, 1.0);
  // An end behind the near plane moves along the segment to it (the near distance as three.js's LineMaterial
  // estimates it from the projection), so w stays positive for the widening below; a segment wholly behind
  // the camera is left out.
  float nearZ = -0.5 * projectionMatrix[3][2] / projectionMatrix[2][2];
  if (hereView.z > nearZ && thereView.z > nearZ) {
    gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
    return;
  }
  if (hereView.z > nearZ) {
    float t = (nearZ - hereView.z) / (thereView.z - hereView.z);
    hereView.xyz = mix(hereView.xyz, thereView.xyz, t);
  } else if (thereView.z > nearZ) {
    float t = (nearZ - thereView.z) / (hereView.z - thereView.z);
    thereView.xyz = mix(thereView.xyz, hereView.xyz, t);
  }
  vec4 here = projectionMatrix * hereView;
  vec4 there = projectionMatrix * thereView;
  // corner.x: -1 at the segment's start, +1 at its end; corner.y: which side.
  vec2 d = (here.xy / here.w - there.xy / there.w) * resolution;
  float len = length(d);
  vec2 along = len > 1e-6 ? (d / len) * corner.x : vec2(1.0, 0.0);
  vec2 across = vec2(-along.y, along.x);
  vec2 offsetPx = (across * corner.y + along * corner.x) * halfWidth;
  gl_Position = here;
  gl_Position.xy += offsetPx / resolution * 2.0 * here.w;
}`;

const FRAGMENT = /* glsl */ `
uniform vec3 tint;
varying vec3 vColour;
void main() {
  gl_FragColor = vec4(vColour * tint, 1.0);
  #include <tonemapping_fragment>
  #include <colorspace_fragment>
}`;

export interface FatSegmentsOptions {
  /** Line width in drawing-buffer pixels. */
  readonly width: number;
  /** A uniform colour (linear RGB); without it, each segment's own colour (setColour). */
  readonly colour?: number;
  readonly depthTest?: boolean;
  readonly depthWrite?: boolean;
}

export class FatSegments {
  readonly mesh: THREE.Mesh<THREE.BufferGeometry, THREE.ShaderMaterial>;
  private readonly position: THREE.BufferAttribute;
  private readonly other: THREE.BufferAttribute;
  private readonly colour: THREE.BufferAttribute;
  /** What commit uploads: the ends, and the per-segment colours unless the colour is uniform. */
  private readonly uploaded: readonly THREE.BufferAttribute[];
  private readonly viewport = new THREE.Vector4();

  constructor(
    readonly capacity: number,
    options: FatSegmentsOptions,
  ) {
    const n = Math.max(1, capacity);
    const geometry = new THREE.BufferGeometry();
    this.position = new THREE.BufferAttribute(new Float32Array(12 * n), 3).setUsage(THREE.DynamicDrawUsage);
    this.other = new THREE.BufferAttribute(new Float32Array(12 * n), 3).setUsage(THREE.DynamicDrawUsage);
    this.colour = new THREE.BufferAttribute(new Float32Array(12 * n).fill(1), 3).setUsage(
      THREE.DynamicDrawUsage,
    );
    this.uploaded =
      options.colour === undefined ? [this.position, this.other, this.colour] : [this.position, this.other];
    const corner = new Float32Array(8 * n);
    const index = new Uint32Array(6 * n);
    for (let s = 0; s < n; s++) {
      corner.set([-1, -1, -1, 1, 1, -1, 1, 1], 8 * s);
      const v = 4 * s;
      // Counter-clockwise on screen (front faces) whichever way the segment runs: corner.y = +1 is to the left.
      index.set([v, v + 2, v + 1, v + 1, v + 2, v + 3], 6 * s);
    }
    geometry.setAttribute('position', this.position);
    geometry.setAttribute('other', this.other);
    geometry.setAttribute('corner', new THREE.BufferAttribute(corner, 2));
    geometry.setAttribute('segmentColour', this.colour);
    geometry.setIndex(new THREE.BufferAttribute(index, 1));
    geometry.setDrawRange(0, 0);
    const material = new THREE.ShaderMaterial({
      vertexShader: VERTEX,
      fragmentShader: FRAGMENT,
      uniforms: {
        resolution: { value: new THREE.Vector2(1, 1) },
        halfWidth: { value: options.width / 2 },
        tint: { value: new THREE.Color(options.colour ?? 0xffffff) },
      },
      depthTest: options.depthTest ?? true,
      depthWrite: options.depthWrite ?? true,
    });
    this.mesh = new THREE.Mesh(geometry, material);
    // The body moves: bounds computed once would cull it wrongly.
    this.mesh.frustumCulled = false;
    this.mesh.onBeforeRender = (renderer) => {
      // The viewport being drawn (the whole drawing buffer, or the one pixel of the shader warm-up).
      renderer.getCurrentViewport(this.viewport);
      material.uniforms.resolution!.value.set(Math.max(1, this.viewport.z), Math.max(1, this.viewport.w));
    };
  }

  /** Segment s from (ax, ay, az) to (bx, by, bz), read from `src` at offsets a and b. */
  set(s: number, src: ArrayLike<number>, a: number, b: number): void {
    const p = this.position.array as Float32Array;
    const o = this.other.array as Float32Array;
    const i = 12 * s;
    for (let j = 0; j < 3; j++) {
      const va = src[a + j]!;
      const vb = src[b + j]!;
      p[i + j] = va;
      p[i + 3 + j] = va;
      p[i + 6 + j] = vb;
      p[i + 9 + j] = vb;
      o[i + j] = vb;
      o[i + 3 + j] = vb;
      o[i + 6 + j] = va;
      o[i + 9 + j] = va;
    }
  }

  /** Segment s's colour (linear RGB). */
  setColour(s: number, r: number, g: number, b: number): void {
    const c = this.colour.array as Float32Array;
    for (let k = 12 * s; k < 12 * s + 12; k += 3) {
      c[k] = r;
      c[k + 1] = g;
      c[k + 2] = b;
    }
  }

  /** Draws segments 0 .. count - 1 (uploading only those). */
  commit(count: number): void {
    this.mesh.geometry.setDrawRange(0, 6 * count);
    this.mesh.visible = count > 0;
    for (const attribute of this.uploaded) {
      attribute.clearUpdateRanges();
      attribute.addUpdateRange(0, 12 * Math.max(1, count));
      attribute.needsUpdate = true;
    }
  }

  dispose(): void {
    this.mesh.geometry.dispose();
    this.mesh.material.dispose();
    this.mesh.removeFromParent();
  }
}
