// The page's side of a loaded OpenSim model: the file button and the status line (what is open, what was refused
// or missing), and while a model runs its own panel (lil-gui: run controls, the pelvis where the root floats, one
// 0..1 slider per muscle filed by side and joints crossed) and its coordinates' readouts. It only reports what
// the user did (ModelPanelActions); the app decides what follows.
import GUI, { type Controller } from 'lil-gui';
import type { ModelInfo, PelvisMode } from '../host/protocol.ts';
import { MESH_EXTENSIONS, modelFolderPlan } from './modelFolders.ts';
import { DEG_PER_RAD } from './readouts.ts';
import { quantiseExcitation } from './urlState.ts';

const SLIDER_STEP = 0.01;

export interface ModelPanelActions {
  /** Every muscle's excitation (the ones not named at 0). */
  excitations(values: Readonly<Record<string, number>>): void;
  select(name: string): void;
  /** Every actuator's control, CoordinateActuators' and body actuators' (multiples of its optimal force; unnamed: 0). */
  controls(values: Readonly<Record<string, number>>): void;
  pause(paused: boolean): void;
  restart(): void;
  pelvis(mode: PelvisMode): void;
  /** Back to gait2392. */
  close(): void;
}

/** The file button and status line, always on the page (above the panel). */
export class ModelLoader {
  readonly element: HTMLElement;
  readonly input: HTMLInputElement;
  private readonly status: HTMLElement;

  constructor(doc: Document, open: (files: readonly File[]) => void) {
    this.element = doc.createElement('section');
    this.element.className = 'model-loader';
    const label = doc.createElement('label');
    label.textContent = 'Open an OpenSim model (.osim, with its meshes): ';
    this.input = doc.createElement('input');
    this.input.type = 'file';
    this.input.multiple = true;
    this.input.accept = ['.osim', ...MESH_EXTENSIONS].join(',');
    this.input.dataset.testid = 'model-file';
    this.input.addEventListener('change', () => {
      const files = [...(this.input.files ?? [])];
      this.input.value = '';
      if (files.length > 0) open(files);
    });
    label.append(this.input);
    this.status = doc.createElement('p');
    this.status.dataset.testid = 'model-status';
    this.status.setAttribute('role', 'status');
    this.element.append(label, this.status);
  }

  /** What the page tells of the model: `kind` is 'error' for a refusal (data-state on the line). */
  say(text: string, kind: 'info' | 'error' = 'info'): void {
    this.status.textContent = text;
    this.status.dataset.state = kind;
  }
}

/**
 * The status line's account of a model: its name, bodies, muscles and coordinates, and its muscles' class (or,
 * when it mixes them, each class with its count).
 */
export function modelSummary(info: ModelInfo): string {
  const counts = `${info.name}: ${info.bodies.length} bodies, ${info.muscles.length} muscles, ${info.coordinates.length} coordinates`;
  const classes = info.muscleClasses;
  if (classes.length === 0) return counts;
  if (classes.length === 1) return `${counts}; ${classes[0]!.name}`;
  return `${counts}; mixed muscle classes: ${classes.map((c) => `${c.count} ${c.name}`).join(', ')}`;
}

export class ModelPanel {
  private readonly gui: GUI;
  private readonly values: Record<string, number> = {};
  private readonly controllers = new Map<string, Controller>();
  /** Actuator sliders' values in N m (N for a translation), by actuator. */
  private readonly torques: Record<string, number> = {};
  private readonly sim = { pelvis: 'fixed' as PelvisMode };
  private readonly playButton: Controller;
  private paused = false;
  private selected: string | null = null;

  constructor(
    container: HTMLElement,
    readonly info: ModelInfo,
    excitations: Readonly<Record<string, number>>,
    private readonly actions: ModelPanelActions,
    /** The actuators' controls at the start (multiples of their optimal force; others 0). */
    controls: Readonly<Record<string, number>> = {},
  ) {
    this.gui = new GUI({ container, title: `Model: ${info.name || 'unnamed'}`, injectStyles: false });
    this.gui.domElement.dataset.testid = 'model-panel';
    const top = {
      close: () => actions.close(),
      play: () => actions.pause(!this.paused),
      restart: () => actions.restart(),
      resetAll: () => {
        for (const name of this.controllers.keys()) this.values[name] = 0;
        for (const c of this.controllers.values()) c.updateDisplay();
        actions.excitations({});
      },
    };
    this.gui.add(top, 'close').name('Back to gait2392');
    this.playButton = this.gui.add(top, 'play').name('Pause');
    this.gui.add(top, 'restart').name('Restart (t = 0)');
    this.gui.add(top, 'resetAll').name('Reset all');
    if (info.pelvis !== null) {
      this.sim.pelvis = info.pelvis;
      this.gui
        .add(this.sim, 'pelvis', ['fixed', 'free'])
        .name('Root')
        .onChange((v: PelvisMode) => actions.pelvis(v));
    }
    if (info.actuators.length > 0) {
      const folder = this.gui.addFolder(
        info.actuators.some((a) => a.onBodies) ? 'Actuators' : 'Coordinate actuators',
      );
      folder.domElement.dataset.folder = 'actuators';
      const translational = new Set(
        info.coordinates.filter((c) => c.motionType === 'translational').map((c) => c.name),
      );
      for (const a of info.actuators) {
        // The slider spans the control bounds times the optimal force (unbounded: one optimal force each way).
        const lo = (a.minControl ?? -1) * a.optimalForce;
        const hi = (a.maxControl ?? 1) * a.optimalForce;
        this.torques[a.name] = Math.min(hi, Math.max(lo, (controls[a.name] ?? 0) * a.optimalForce));
        // A body actuator: its bodies and its own unit.
        const unit = a.onBodies?.unit ?? (translational.has(a.coordinate) ? 'N' : 'N m');
        const drives = a.onBodies?.bodies.join(' / ') ?? a.coordinate;
        const c = folder
          .add(this.torques, a.name, lo, hi, (hi - lo) / 200)
          .name(`${a.name} → ${drives} (${unit})`)
          .onChange(() => actions.controls(this.controls()));
        c.domElement.dataset.actuator = a.name;
      }
    }
    const labels = new Map(info.muscles.map((m) => [m.name, m.label]));
    for (const plan of modelFolderPlan(info)) {
      const folder = this.gui.addFolder(plan.title);
      folder.domElement.dataset.folder = plan.id;
      for (const name of plan.muscles) {
        this.values[name] = excitations[name] ?? 0;
        const c = folder
          .add(this.values, name, 0, 1, SLIDER_STEP)
          .name(labels.get(name) ?? name)
          .onChange((v: number) => this.changed(name, v));
        c.domElement.dataset.muscle = name;
        c.$name.addEventListener('click', () => actions.select(name));
        this.controllers.set(name, c);
      }
    }
  }

  private changed(name: string, raw: number): void {
    const v = quantiseExcitation(raw);
    if (this.values[name] !== v) {
      this.values[name] = v;
      this.controllers.get(name)?.updateDisplay();
    }
    this.actions.excitations(this.excitations());
  }

  /** The sliders' excitations, zeros left out. */
  excitations(): Record<string, number> {
    return Object.fromEntries(Object.entries(this.values).filter(([, v]) => v > 0));
  }

  /** The actuator sliders as controls (value / optimal force), zeros left out. */
  controls(): Record<string, number> {
    const out: Record<string, number> = {};
    for (const a of this.info.actuators) {
      const u = this.torques[a.name]! / a.optimalForce;
      if (u !== 0) out[a.name] = u;
    }
    return out;
  }

  setPaused(paused: boolean): void {
    if (paused === this.paused) return;
    this.paused = paused;
    this.playButton.name(paused ? 'Run' : 'Pause');
  }

  setSelected(name: string | null): void {
    if (this.selected) this.controllers.get(this.selected)?.domElement.classList.remove('selected');
    this.selected = name;
    if (name) this.controllers.get(name)?.domElement.classList.add('selected');
  }

  dispose(): void {
    this.gui.destroy();
  }
}

/** The loaded model's coordinates, one row each (deg or m), with data-coordinate and a full-precision data-value. */
export class ModelReadouts {
  readonly element: HTMLTableElement;
  private readonly cells: { cell: HTMLTableCellElement; scale: number }[];

  constructor(doc: Document, info: ModelInfo, coordinates: readonly string[]) {
    this.element = doc.createElement('table');
    this.element.className = 'model-readouts';
    this.element.dataset.testid = 'model-readouts';
    const byName = new Map(info.coordinates.map((c) => [c.name, c]));
    const body = this.element.createTBody();
    this.cells = coordinates.map((name) => {
      const row = body.insertRow();
      const th = doc.createElement('th');
      const c = byName.get(name);
      const rotational = c?.motionType !== 'translational';
      th.textContent = `${name} (${rotational ? 'deg' : 'm'})${c?.locked ? ', locked' : ''}`;
      row.append(th);
      const cell = row.insertCell();
      cell.dataset.coordinate = name;
      cell.textContent = '–';
      return { cell, scale: rotational ? DEG_PER_RAD : 1 };
    });
  }

  update(values: Float64Array, text: boolean): void {
    this.cells.forEach(({ cell, scale }, i) => {
      const v = values[i]! * scale;
      cell.dataset.value = String(v);
      if (text) cell.textContent = v.toFixed(scale === 1 ? 4 : 1);
    });
  }
}
