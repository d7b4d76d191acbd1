// All muscles as one set of fat line segments through their active path points, coloured by activation
// (seed eq. 10, or the colour-blind-safe scale), plus a halo drawn under the selected and the hovered muscle.
import * as THREE from 'three';
import { M_ACTIVATION, M_POINT_COUNT, MUSCLE_STRIDE, type SimLayout } from '../../host/protocol.ts';
import { type ColourScale, scaleColour, srgbToLinear } from '../colour.ts';
import { FatSegments } from './fatSegments.ts';

/** Line width in CSS pixels. */
export const MUSCLE_WIDTH = 4;
/** Narrowest line in drawing-buffer pixels: thinner lines break up into dots without antialiasing. */
const MIN_DEVICE_WIDTH = 3;
const deviceWidth = (css: number, pixelRatio: number) =>
  Math.max(MIN_DEVICE_WIDTH, Math.round(css * pixelRatio));
const HALO_WIDTH = 9;
/**
 * Shortest segment drawn (m): a wrapped path's surface points (every 2 mm over a wrap) are drawn as chords of at
 * least this length, its last point kept. On a 2 cm cylinder a 1 cm chord lies within 0.63 mm of the arc, under a
 * pixel until the camera comes within a body's width; the segments a frame of Rajagopal's model drew went from 560
 * to 278-280. A point is left out only where the path runs on nearly straight through it (CORNER): a via point
 * within 1 cm of the one before still turns the line.
 */
const MIN_SEGMENT = 0.01;
/** A point left out lies within this (m) of the line from the last point drawn to the next point. */
const CORNER = 0.001;
const SELECTED_HALO = 0xffffff;
const HOVER_HALO = 0xffd54a;

export class MuscleLines {
  /** The colour scale of the activations (the view sets it, SceneView.setColourScale). Read at each update. */
  scale: ColourScale = 'seed';
  readonly root = new THREE.Group();
  private readonly main: FatSegments;
  private readonly halos: { segments: FatSegments; muscle: number }[];
  private readonly colour = [0, 0, 0];
  /** Segments the last update drew (all muscles, halos left out). */
  segments = 0;

  /**
   * @param linear the renderer encodes its output to sRGB (colour management on): vertex colours must be linear.
   *   Otherwise they go to the screen as they are, the seed's display values.
   */
  constructor(
    private readonly layout: SimLayout,
    pixelRatio: number,
    private readonly linear = true,
  ) {
    const capacity = layout.pointCapacity.reduce((s, c) => s + Math.max(0, c - 1), 0);
    this.main = new FatSegments(capacity, { width: deviceWidth(MUSCLE_WIDTH, pixelRatio) });
    const longest = Math.max(...layout.pointCapacity) - 1;
    this.halos = [SELECTED_HALO, HOVER_HALO].map((colour) => {
      // Drawn after the bones and before the muscles (renderOrder), writing no depth: the muscle's own colour
      // shows inside its halo. Not depth-tested: the halo of a muscle behind a bone still shows where it is.
      const segments = new FatSegments(longest, {
        width: deviceWidth(HALO_WIDTH, pixelRatio),
        colour,
        depthWrite: false,
        depthTest: false,
      });
      segments.mesh.renderOrder = 1;
      return { segments, muscle: -1 };
    });
    for (const h of this.halos) this.root.add(h.segments.mesh);
    // After the bones (0) and the halos (1): depth-tested against the bones, drawn over the halos.
    this.main.mesh.renderOrder = 2;
    this.root.add(this.main.mesh);
  }

  /** Halo muscle indices (-1: none). */
  setHighlights(selected: number, hovered: number): void {
    this.halos[0]!.muscle = selected;
    this.halos[1]!.muscle = hovered === selected ? -1 : hovered;
  }

  /** Redraws from a frame's point slots and per-muscle floats (FrameBuffers layout). */
  update(points: Float32Array, muscles: Float32Array): void {
    const c = this.colour;
    const scale = this.scale;
    let n = 0;
    for (let m = 0; m < this.layout.muscles.length; m++) {
      const count = muscles[MUSCLE_STRIDE * m + M_POINT_COUNT]!;
      scaleColour(scale, muscles[MUSCLE_STRIDE * m + M_ACTIVATION]!, c);
      // Linear vertex colours: the renderer's sRGB output brings back the seed's display values.
      const r = this.linear ? srgbToLinear(c[0]!) : c[0]!;
      const g = this.linear ? srgbToLinear(c[1]!) : c[1]!;
      const b = this.linear ? srgbToLinear(c[2]!) : c[2]!;
      const first = this.layout.pointFirst[m]!;
      let from = 3 * first;
      for (let k = 1; k < count; k++) {
        const to = 3 * (first + k);
        // An interior point nearer than MIN_SEGMENT to the last one drawn, on the way to the next, is left out.
        if (k + 1 < count) {
          const dx = points[to]! - points[from]!;
          const dy = points[to + 1]! - points[from + 1]!;
          const dz = points[to + 2]! - points[from + 2]!;
          if (dx * dx + dy * dy + dz * dz < MIN_SEGMENT * MIN_SEGMENT) {
            const ex = points[to + 3]! - points[from]!;
            const ey = points[to + 4]! - points[from + 1]!;
            const ez = points[to + 5]! - points[from + 2]!;
            // |d x e| / |e|: the point's distance from the line to the next point.
            const cx = dy * ez - dz * ey;
            const cy = dz * ex - dx * ez;
            const cz = dx * ey - dy * ex;
            if (cx * cx + cy * cy + cz * cz < CORNER * CORNER * (ex * ex + ey * ey + ez * ez)) continue;
          }
        }
        this.main.set(n, points, from, to);
        this.main.setColour(n, r, g, b);
        n++;
        from = to;
      }
    }
    this.main.commit(n);
    this.segments = n;
    for (const h of this.halos) {
      let k = 0;
      if (h.muscle >= 0) {
        const count = muscles[MUSCLE_STRIDE * h.muscle + M_POINT_COUNT]!;
        const first = this.layout.pointFirst[h.muscle]!;
        for (; k + 1 < count; k++) {
          const s = 3 * (first + k);
          h.segments.set(k, points, s, s + 3);
        }
      }
      h.segments.commit(k);
    }
  }

  dispose(): void {
    this.main.dispose();
    for (const h of this.halos) h.segments.dispose();
    this.root.removeFromParent();
  }
}
