// Rapier's WASM module, initialised once per process or worker (the compat build inlines the binary, so this
// works the same in Node and in a browser Web Worker).
import RAPIER from '@dimforge/rapier3d-compat';

export type Rapier = typeof RAPIER;

let ready: Promise<Rapier> | undefined;

export function loadRapier(): Promise<Rapier> {
  ready ??= RAPIER.init().then(() => RAPIER);
  return ready;
}
