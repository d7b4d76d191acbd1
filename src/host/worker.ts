// The simulation's module Web Worker: binds SimHost to the worker's global scope and ticks it. A bad page
// message is answered with a non-fatal `error` and the worker runs on; a simulation that throws is reported
// as a fatal `error` (the page offers a restart).
/// <reference lib="webworker" />

import { createModelPlant } from '../sim/modelPlant.ts';
import { loadRapier } from '../sim/rapier.ts';
import { Simulation } from '../sim/simulation.ts';
import { type FromWorker, postToPage } from './protocol.ts';
import { SimHost } from './workerHost.ts';

declare const self: DedicatedWorkerGlobalScope;

/** Tick period, ms: a few steps a tick at 2 ms steps; frames go out at most once a tick. */
const TICK_MS = 4;

// Compile Rapier's WASM now, while the page is still fetching the model.
void loadRapier();

const host = new SimHost({
  post: (message: FromWorker) => postToPage(self, message),
  now: () => performance.now() / 1000,
  createSimulation: (model, options) => Simulation.create(model, options),
  createModelSimulation: (model, options) => createModelPlant(model, options),
});

// The data is whatever the page sent: SimHost checks it before acting on it.
self.addEventListener('message', (event: MessageEvent<unknown>) => {
  void host.receive(event.data);
});
self.addEventListener('messageerror', () => host.unreadable());

function loop(): void {
  host.tick();
  setTimeout(loop, TICK_MS);
}
loop();
