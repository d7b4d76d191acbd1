// The reader on this app's own files: what the .mot and .sto writers write reads back to the same coordinates
// (and, from the .sto, activations) at every sample time.
import { describe, expect, it } from 'vitest';
import { coordinatesAt, mapMotion, valueAt } from '../../../src/model/motion/mapping.ts';
import { motColumns, writeMot } from '../../../src/model/motion/mot.ts';
import { readMotion } from '../../../src/model/motion/read.ts';
import type { MotionSamples } from '../../../src/model/motion/samples.ts';
import { writeSto } from '../../../src/model/motion/sto.ts';
import { buildRagdollSpec, ragdollCoordinates } from '../../../src/model/ragdoll/spec.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();
const spec = buildRagdollSpec(model);
const coordinates = ragdollCoordinates(model, spec);
const muscles = model.muscles.map((m) => m.name);
const count = 7;
// Values of every size and sign, from a fixed recipe (no randomness): angles up to about 2 rad, metres near 1.
const at = (s: number, i: number) => Math.sin(1.3 * s + 0.7 * i) * (1 + i / 10) + (i === 4 ? 0.9 : 0);
const samples: MotionSamples = {
  coordinates,
  muscles,
  count,
  time: Array.from({ length: count }, (_, s) => s / 100),
  values: Array.from({ length: count * coordinates.length }, (_, k) =>
    at(Math.floor(k / coordinates.length), k % coordinates.length),
  ),
  speeds: new Array(count * coordinates.length).fill(0.5),
  activations: Array.from({ length: count * muscles.length }, (_, k) => 0.01 + ((k * 37) % 99) / 100),
  fiberLengths: new Array(count * muscles.length).fill(0.1),
  forces: new Array(count * muscles.length).fill(10),
};

describe('readMotion on the files this app writes', () => {
  it('reads its .mot (degrees) back to every coordinate at every sample, to rounding', () => {
    const text = writeMot('run', samples, motColumns(coordinates, model.coordinates));
    const motion = readMotion(text, { fileName: 'run.mot' });
    expect(motion.inDegrees).toBe(true);
    expect(motion.warnings).toEqual([]);
    const mapping = mapMotion(motion, model, spec);
    expect(mapping.played).toEqual(coordinates);
    expect(mapping.unused).toEqual([]);
    const q = new Float64Array(coordinates.length);
    let worst = 0;
    for (let s = 0; s < count; s++) {
      coordinatesAt(motion, mapping, s / 100, q);
      for (let i = 0; i < coordinates.length; i++) {
        worst = Math.max(worst, Math.abs(q[i]! - samples.values[s * coordinates.length + i]!));
      }
    }
    // Radians to degrees and back: a rounding or two (measured 4.4e-16 rad).
    expect(worst).toBeLessThan(2e-15);
  });

  it('reads its .sto (radians, state names) back exactly, with the activations', () => {
    const text = writeSto('states', model, samples, 'fiber_length');
    const motion = readMotion(text, { fileName: 'states.sto' });
    expect(motion.inDegrees).toBe(false);
    const mapping = mapMotion(motion, model, spec);
    // gait2392's coordinates (the ragdoll's own neck and arms are not in OpenSim's states).
    expect(mapping.played).toEqual(coordinates.filter((c) => model.coordinates.some((m) => m.name === c)));
    expect(mapping.lacking).toEqual(['subtalar_angle_r', 'mtp_angle_r', 'subtalar_angle_l', 'mtp_angle_l']);
    expect(mapping.hasActivations).toBe(true);
    expect(Array.from(mapping.activations).every((k) => k >= 0)).toBe(true);
    const q = new Float64Array(coordinates.length);
    for (let s = 0; s < count; s++) {
      coordinatesAt(motion, mapping, s / 100, q);
      for (const c of mapping.played) {
        const i = coordinates.indexOf(c);
        expect(q[i]).toBe(samples.values[s * coordinates.length + i]);
      }
      for (let m = 0; m < muscles.length; m++) {
        expect(valueAt(motion, mapping.activations[m]!, s / 100)).toBe(
          samples.activations[s * muscles.length + m],
        );
      }
    }
  });
});
