import type * as THREE from 'three';
import { describe, expect, it } from 'vitest';
import { M_ACTIVATION, M_POINT_COUNT, MUSCLE_STRIDE, type SimLayout } from '../../../src/host/protocol.ts';
import { scaleColour, srgbToLinear } from '../../../src/ui/colour.ts';
import { MuscleLines } from '../../../src/ui/scene/muscleLines.ts';

const layout: SimLayout = {
  dt: 0.002,
  config: { pelvis: 'fixed', preset: 'seed', activationDynamics: true, muscleModel: 'thelen' },
  bodies: [],
  muscles: ['a', 'b'],
  pointFirst: [0, 3],
  pointCapacity: [3, 2],
  coordinates: [],
  groundHeight: null,
};
// Muscle a: three points (two segments) at activation 0; muscle b: two points (one segment) fully active.
const points = Float32Array.of(0, 0, 0, 0, 1, 0, 0, 2, 0, 1, 0, 0, 1, 1, 0);
const muscles = new Float32Array(MUSCLE_STRIDE * 2);
muscles[M_POINT_COUNT] = 3;
muscles[MUSCLE_STRIDE + M_ACTIVATION] = 1;
muscles[MUSCLE_STRIDE + M_POINT_COUNT] = 2;

/** The colour of segment s (its first vertex) in the muscles' mesh (drawn last, over the halos). */
function segmentColour(lines: MuscleLines, s: number): number[] {
  const mesh = lines.root.children.find((c) => c.renderOrder === 2) as THREE.Mesh;
  const colour = mesh.geometry.getAttribute('segmentColour');
  return [colour.getX(4 * s), colour.getY(4 * s), colour.getZ(4 * s)];
}

describe('muscle lines', () => {
  it('colour each segment by its muscle activation in the page scale, read at every update', () => {
    const lines = new MuscleLines(layout, 1, false);
    lines.update(points, muscles);
    expect(segmentColour(lines, 0)).toEqual([1, 0, 0]);
    expect(segmentColour(lines, 1)).toEqual([1, 0, 0]);
    expect(segmentColour(lines, 2)[1]).toBeCloseTo(0.8, 6);
    lines.scale = 'cb';
    lines.update(points, muscles);
    const rest = scaleColour('cb', 0);
    const full = scaleColour('cb', 1);
    for (let k = 0; k < 3; k++) {
      expect(segmentColour(lines, 0)[k]).toBeCloseTo(rest[k]!, 6);
      expect(segmentColour(lines, 2)[k]).toBeCloseTo(full[k]!, 6);
    }
    lines.dispose();
  });

  it('hand three.js linear colours when the renderer encodes to sRGB', () => {
    const lines = new MuscleLines(layout, 1, true);
    lines.scale = 'cb';
    lines.update(points, muscles);
    const rest = scaleColour('cb', 0);
    for (let k = 0; k < 3; k++) expect(segmentColour(lines, 0)[k]).toBeCloseTo(srgbToLinear(rest[k]!), 6);
    lines.dispose();
  });
});

describe('muscle lines over a wrap', () => {
  // One muscle: a point, a 2 cm cylinder's arc of 2 mm steps (half a turn), a point.
  const r = 0.02;
  const arc = Array.from({ length: 32 }, (_, k) => {
    const a = (Math.PI * k) / 31;
    return [r * Math.cos(a), r * Math.sin(a), 0];
  });
  const path = [[0.05, -0.1, 0], ...arc, [-0.05, -0.1, 0]];
  const wrapLayout: SimLayout = { ...layout, muscles: ['w'], pointFirst: [0], pointCapacity: [path.length] };
  const wrapPoints = Float32Array.from(path.flat());
  const wrapMuscles = new Float32Array(MUSCLE_STRIDE);
  wrapMuscles[M_POINT_COUNT] = path.length;

  /** The drawn segments' ends. */
  function ends(lines: MuscleLines): [number[], number[]][] {
    const mesh = lines.root.children.find((c) => c.renderOrder === 2) as THREE.Mesh;
    const p = mesh.geometry.getAttribute('position');
    const at = (v: number) => [p.getX(v), p.getY(v), p.getZ(v)];
    return Array.from({ length: lines.segments }, (_, s) => [at(4 * s), at(4 * s + 2)]);
  }

  it('draw chords of at least 1 cm through its points, joined end to end from its first point to its last', () => {
    const lines = new MuscleLines(wrapLayout, 1, false);
    lines.update(wrapPoints, wrapMuscles);
    const e = ends(lines);
    // 33 segments between the given points; drawn: one to the arc, 6 chords of 5 steps on it, one to the end.
    expect(e.length).toBe(8);
    expect(e[0]![0]).toEqual(path[0]!.map(Math.fround));
    expect(e.at(-1)![1]).toEqual(path.at(-1)!.map(Math.fround));
    for (let s = 0; s < e.length; s++) {
      const [a, b] = e[s]!;
      if (s > 0) expect(a).toEqual(e[s - 1]![1]);
      // The last may be shorter: the path's end is always drawn.
      if (s + 1 < e.length)
        expect(Math.hypot(b[0]! - a[0]!, b[1]! - a[1]!, b[2]! - a[2]!)).toBeGreaterThan(0.01);
      // Every chord on the arc stays within 0.65 mm of it (its middle is nearest the axis).
      if (Math.hypot(a[0]!, a[1]!) < r + 1e-6 && Math.hypot(b[0]!, b[1]!) < r + 1e-6) {
        const mid = Math.hypot((a[0]! + b[0]!) / 2, (a[1]! + b[1]!) / 2);
        expect(r - mid).toBeLessThan(6.5e-4);
      }
    }
    lines.dispose();
  });

  it('keep a via point within 1 cm of the one before where the path turns there', () => {
    // Two points 5 mm apart, the path turning 90 degrees at the second.
    const turn: SimLayout = { ...layout, muscles: ['t'], pointFirst: [0], pointCapacity: [4] };
    const q = Float32Array.of(0, 0, 0, 0, -0.1, 0, 0.005, -0.1, 0, 0.005, -0.2, 0);
    const m = new Float32Array(MUSCLE_STRIDE);
    m[M_POINT_COUNT] = 4;
    const lines = new MuscleLines(turn, 1, false);
    lines.update(q, m);
    expect(lines.segments).toBe(3);
    lines.dispose();
  });
});
