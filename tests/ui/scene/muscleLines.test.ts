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
