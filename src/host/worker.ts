// The simulation's module Web Worker: binds SimHost to the worker's global scope and ticks it. Anything that
// throws is reported to the page as an `error` message (the page offers a restart).
/// <reference lib="webworker" />

import { loadRapier } from '../sim/rapier.ts';
import { Simulation } from '../sim/simulation.ts';
import { type FromWorker, postToPage, type ToWorker } from './protocol.ts';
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
});

self.addEventListener('message', (event: MessageEvent<ToWorker>) => {
  void host.receive(event.data);
});

function loop(): void {
  host.tick();
  setTimeout(loop, TICK_MS);
}
loop();
