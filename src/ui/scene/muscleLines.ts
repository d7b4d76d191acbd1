// All muscles as one set of fat line segments through their active path points, coloured by activation
// (seed eq. 10), plus a halo drawn under the selected and the hovered muscle.
import * as THREE from 'three';
import { LineMaterial } from 'three/examples/jsm/lines/LineMaterial.js';
import { LineSegments2 } from 'three/examples/jsm/lines/LineSegments2.js';
import { LineSegmentsGeometry } from 'three/examples/jsm/lines/LineSegmentsGeometry.js';
import { M_ACTIVATION, M_POINT_COUNT, MUSCLE_STRIDE, type SimLayout } from '../../sim/protocol.ts';
import { muscleColour, srgbToLinear } from '../colour.ts';

/** Line width in CSS pixels. */
export const MUSCLE_WIDTH = 4;
/** Narrowest line in drawing-buffer pixels: thinner fat lines break up into dots without antialiasing. */
const MIN_DEVICE_WIDTH = 3;
const deviceWidth = (css: number, pixelRatio: number) =>
  Math.max(MIN_DEVICE_WIDTH, Math.round(css * pixelRatio));
const HALO_WIDTH = 9;
const SELECTED_HALO = 0xffffff;
const HOVER_HALO = 0xffd54a;

class Segments {
  readonly geometry = new LineSegmentsGeometry();
  readonly line: LineSegments2;
  readonly positions: Float32Array;
  readonly colours: Float32Array | null;
  private readonly start: THREE.InterleavedBufferAttribute;
  private readonly colourStart: THREE.InterleavedBufferAttribute | null = null;

  constructor(capacity: number, material: LineMaterial, coloured: boolean) {
    this.positions = new Float32Array(6 * Math.max(1, capacity));
    this.geometry.setPositions(this.positions);
    this.start = this.geometry.getAttribute('instanceStart') as THREE.InterleavedBufferAttribute;
    this.start.data.setUsage(THREE.DynamicDrawUsage);
    if (coloured) {
      this.colours = new Float32Array(6 * Math.max(1, capacity));
      this.geometry.setColors(this.colours);
      this.colourStart = this.geometry.getAttribute('instanceColorStart') as THREE.InterleavedBufferAttribute;
      this.colourStart.data.setUsage(THREE.DynamicDrawUsage);
    } else {
      this.colours = null;
    }
    this.line = new LineSegments2(this.geometry, material);
    // The body moves: the bounds computed at creation would cull it wrongly.
    this.line.frustumCulled = false;
    this.geometry.instanceCount = 0;
  }

  commit(count: number): void {
    this.geometry.instanceCount = count;
    this.start.data.needsUpdate = true;
    if (this.colourStart) this.colourStart.data.needsUpdate = true;
  }

  dispose(): void {
    this.geometry.dispose();
  }
}

export class MuscleLines {
  readonly root = new THREE.Group();
  private readonly main: Segments;
  private readonly halos: { segments: Segments; material: LineMaterial; muscle: number }[];
  private readonly material: LineMaterial;
  private readonly colour = [0, 0, 0];

  constructor(
    private readonly layout: SimLayout,
    pixelRatio: number,
  ) {
    const capacity = layout.pointCapacity.reduce((s, c) => s + Math.max(0, c - 1), 0);
    this.material = new LineMaterial({
      linewidth: deviceWidth(MUSCLE_WIDTH, pixelRatio),
      vertexColors: true,
    });
    this.main = new Segments(capacity, this.material, true);
    const longest = Math.max(...layout.pointCapacity) - 1;
    this.halos = [SELECTED_HALO, HOVER_HALO].map((colour) => {
      // Drawn after the bones and before the muscles (renderOrder), writing no depth: the muscle's own colour
      // shows inside its halo. Not depth-tested: the halo of a muscle behind a bone still shows where it is.
      const material = new LineMaterial({
        linewidth: deviceWidth(HALO_WIDTH, pixelRatio),
        color: colour,
        depthWrite: false,
        depthTest: false,
      });
      const segments = new Segments(longest, material, false);
      segments.line.renderOrder = 1;
      return { segments, material, muscle: -1 };
    });
    for (const h of this.halos) this.root.add(h.segments.line);
    // After the bones (0) and the halos (1): depth-tested against the bones, drawn over the halos.
    this.main.line.renderOrder = 2;
    this.root.add(this.main.line);
  }

  /** Halo muscle indices (-1: none). */
  setHighlights(selected: number, hovered: number): void {
    this.halos[0]!.muscle = selected;
    this.halos[1]!.muscle = hovered === selected ? -1 : hovered;
  }

  /** Redraws from a frame's point slots and per-muscle floats (FrameBuffers layout). */
  update(points: Float32Array, muscles: Float32Array): void {
    const pos = this.main.positions;
    const col = this.main.colours!;
    const c = this.colour;
    let n = 0;
    for (let m = 0; m < this.layout.muscles.length; m++) {
      const count = muscles[MUSCLE_STRIDE * m + M_POINT_COUNT]!;
      muscleColour(muscles[MUSCLE_STRIDE * m + M_ACTIVATION]!, c);
      // Vertex colours are linear; the renderer's sRGB output brings back the seed's display values.
      const r = srgbToLinear(c[0]!);
      const g = srgbToLinear(c[1]!);
      const b = srgbToLinear(c[2]!);
      const first = this.layout.pointFirst[m]!;
      for (let k = 0; k + 1 < count; k++) {
        const s = 3 * (first + k);
        const o = 6 * n;
        for (let j = 0; j < 6; j++) pos[o + j] = points[s + j]!;
        col[o] = r;
        col[o + 1] = g;
        col[o + 2] = b;
        col[o + 3] = r;
        col[o + 4] = g;
        col[o + 5] = b;
        n++;
      }
    }
    this.main.commit(n);
    for (const h of this.halos) {
      let k = 0;
      if (h.muscle >= 0) {
        const count = muscles[MUSCLE_STRIDE * h.muscle + M_POINT_COUNT]!;
        const first = this.layout.pointFirst[h.muscle]!;
        for (; k + 1 < count; k++) {
          const s = 3 * (first + k);
          for (let j = 0; j < 6; j++) h.segments.positions[6 * k + j] = points[s + j]!;
        }
      }
      h.segments.commit(k);
    }
  }

  dispose(): void {
    this.main.dispose();
    this.material.dispose();
    for (const h of this.halos) {
      h.segments.dispose();
      h.material.dispose();
    }
    this.root.removeFromParent();
  }
}
