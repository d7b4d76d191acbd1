// The worker host (src/host/workerHost.ts) as its tests drive it: the real simulations (the ragdoll's and a loaded
// model's), a wall clock moved by hand, and every message it posted.
import type { FromWorker } from '../../src/host/protocol.ts';
import { SimHost } from '../../src/host/workerHost.ts';
import { ModelSimulation } from '../../src/sim/modelSimulation.ts';
import { Simulation } from '../../src/sim/simulation.ts';

/** The default run's config (SimConfig: the app's defaults), for the worker-host tests. */
export const CONFIG = {
  pelvis: 'fixed',
  preset: 'seed',
  activationDynamics: true,
  muscleModel: 'thelen',
  feet: 'hinge',
} as const;

export function testHost() {
  const sent: FromWorker[] = [];
  /** The wall clock (s), moved by hand. */
  const clock = { now: 0 };
  const host = new SimHost({
    post: (m) => sent.push(m),
    now: () => clock.now,
    createSimulation: (mdl, options) => Simulation.create(mdl, options),
    createModelSimulation: (mdl, options) => ModelSimulation.create(mdl, options),
  });
  /** The messages of one type posted so far. */
  const of = <T extends FromWorker['type']>(type: T) =>
    sent.filter((m): m is Extract<FromWorker, { type: T }> => m.type === type);
  return { host, sent, clock, of };
}
