// The ragdoll world's own step (world.ts stepper) is Rapier's World.step() without its per-step bookkeeping:
// the same bodies after the same impulses, bit for bit, through contacts and joint limits.
import { describe, expect, it } from 'vitest';
import { buildRagdollSpec } from '../../src/model/ragdoll/spec.ts';
import { loadRapier } from '../../src/sim/rapier.ts';
import { buildWorld, type RagdollWorld } from '../../src/sim/world.ts';
import { loadRepoModel } from '../helpers/model.ts';

function trajectory(rw: RagdollWorld, stepWith: () => void, steps: number): number[] {
  const out: number[] = [];
  for (let s = 0; s < steps; s++) {
    rw.bodies.forEach((b, i) => {
      if (!b.isDynamic()) return;
      // A kick that changes with time and body, so the limbs swing into their limits and the ground.
      b.applyTorqueImpulse({ x: Math.sin(0.05 * s + i), y: 0.5 * Math.cos(0.03 * s * i), z: 0.2 }, false);
    });
    stepWith();
    for (const b of rw.bodies) {
      const t = b.translation();
      const r = b.rotation();
      out.push(t.x, t.y, t.z, r.x, r.y, r.z, r.w);
    }
  }
  return out;
}

describe('ragdoll world', () => {
  it('steps exactly as World.step() does', async () => {
    const R = await loadRapier();
    const spec = buildRagdollSpec(loadRepoModel(), { totalMass: 86 });
    const options = {
      mode: 'free' as const,
      gravity: 9.81,
      dt: 0.002,
      lockLumbar: false,
      solverIterations: 2,
      pgsIterations: 4,
    };
    const a = buildWorld(R, spec, options);
    const b = buildWorld(R, spec, options);
    try {
      const own = trajectory(a, a.step, 400);
      const rapier = trajectory(b, () => b.world.step(), 400);
      expect(own).toEqual(rapier);
      // The run moved: the body fell and the kicks turned the limbs.
      expect(own.slice(-7 * spec.bodies.length)).not.toEqual(own.slice(0, 7 * spec.bodies.length));
    } finally {
      a.free();
      b.free();
    }
  });
});
