// Page entry, kept small so the worker (Rapier's WASM inside) starts loading at once: the worker, the model
// fetch and the app's code (three.js, lil-gui, uPlot) then load side by side. A failure to load shows in the page.

import { parseAnyModel, parseModel } from '../model/load.ts';
import { poseCoordinates } from '../model/ragdoll/poseCoordinates.ts';
import type { AppElements } from './app.ts';
import { DEFAULT_SPEED, SimClient } from './simClient.ts';
import { decodeHash, runOf } from './urlState.ts';

function element(id: string): HTMLElement {
  const e = document.getElementById(id);
  if (!e) throw new Error(`index.html has no #${id}`);
  return e;
}

async function fetchJson(file: string): Promise<unknown> {
  const response = await fetch(new URL(file, document.baseURI));
  if (!response.ok) throw new Error(`${file}: HTTP ${response.status}`);
  return response.json();
}

/** The Thelen model the body is built from, and OpenSim's Millard version of it (the 'millard' muscle model). */
async function loadModels() {
  const [thelen, millard] = await Promise.all([fetchJson('muscles.json'), fetchJson('muscles-millard.json')]);
  performance.mark('musclepose:fetched');
  return { model: parseModel(thelen), millardModel: parseAnyModel(millard) };
}

async function main(): Promise<void> {
  const client = new SimClient();
  const elements: AppElements = {
    viewport: element('viewport'),
    panel: element('panel'),
    side: element('side'),
    root: element('app'),
    panelToggle: element('panel-toggle') as HTMLButtonElement,
    tooltip: element('tooltip'),
    warnings: element('warnings'),
    failure: element('failure'),
  };
  try {
    const code = import('./app.ts');
    const { model, millardModel } = await loadModels();
    performance.mark('musclepose:model');
    // The worker can build the simulation while the app's code (three.js, lil-gui, uPlot) still loads.
    const opened = decodeHash(
      location.hash,
      model.muscles.map((m) => m.name),
      poseCoordinates(model),
    );
    client.send({
      type: 'init',
      model,
      millardModel,
      run: runOf(opened.state),
      paused: false,
      speed: DEFAULT_SPEED,
    });
    const { App } = await code;
    performance.mark('musclepose:code');
    const app = new App(document, model, millardModel, elements, client, opened);
    performance.mark('musclepose:app');
    // In development, a hot update re-runs this module: the old app lets go of its worker and listeners first.
    import.meta.hot?.dispose(() => app.dispose());
  } catch (e) {
    client.terminate();
    const failure = elements.failure;
    const message = failure.querySelector('[data-role="message"]');
    if (message)
      message.textContent = `The app could not start: ${e instanceof Error ? e.message : String(e)}`;
    failure.querySelector('button')?.remove();
    failure.hidden = false;
  }
}

void main();
