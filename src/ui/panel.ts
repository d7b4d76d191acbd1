// The lil-gui panel: link and reset, the muscles' colour scale (with its key), presets, simulation controls, the Pose folder (pose control on/off, pose
// presets, a target slider per controlled coordinate in degrees), a filter box, mirror left/right, and one
// 0..1 slider with its number box per muscle, filed in folders by side and function. It only reports what
// the user did (PanelActions); the app decides what follows.
import GUI, { type Controller } from 'lil-gui';
import {
  BALANCES,
  type Balance,
  DEFAULT_BALANCE,
  FEET,
  type Feet,
  MAX_STRIDE,
  MUSCLE_MODELS,
  PELVIS_MODES,
  PRESETS,
  type SimConfig,
} from '../host/protocol.ts';
import type { PoseCoordinate } from '../model/ragdoll/poseCoordinates.ts';
import type { Model } from '../model/schema.ts';
import { balanceNote } from './balanceNote.ts';
import { type ColourScale, scaleGradient } from './colour.ts';
import { folderPlan, mirrorOf } from './folders.ts';
import { EXCITATION_PATTERNS, type ExcitationPattern } from './patterns.ts';
import { coordinateLabel } from './plotCoordinates.ts';
import { NAMED_POSES, type NamedPose } from './poses.ts';
import { DEG_PER_RAD, toDegrees } from './readouts.ts';
import { quantiseExcitation, quantiseTarget } from './urlState.ts';

/** The slider's own granularity. */
const SLIDER_STEP = 0.01;
/** Target sliders' granularity, deg. */
const TARGET_STEP_DEG = 0.5;
/** m: the Stride slider's step. */
const STRIDE_STEP = 0.05;

/** The push size at start (N s: SCONE's standing-balance example, 150 N x 0.1 s) and each push's duration (s). */
const DEFAULT_PUSH_IMPULSE = 15;
export const PUSH_DURATION = 0.1;
/** Label, data-push id and ground direction of each push button (x forward, y up, z to the body's right). */
const PUSH_DIRECTIONS = [
  ['Push forward', 'forward', [1, 0, 0]],
  ['Push backward', 'backward', [-1, 0, 0]],
  ['Push left', 'left', [0, 0, -1]],
  ['Push right', 'right', [0, 0, 1]],
] as const;

export interface PanelActions {
  /** The user set muscle excitations (one, or two with mirroring). */
  excitations(values: Readonly<Record<string, number>>): void;
  select(name: string): void;
  resetAll(): void;
  pattern(pattern: ExcitationPattern): void;
  pause(paused: boolean): void;
  step(): void;
  restart(): void;
  speed(speed: number): void;
  config(config: SimConfig): void;
  copyLink(): void;
  /** Pose control switched on or off. */
  poseControl(enabled: boolean): void;
  /** The user set one coordinate's target (rad, quantised). */
  target(name: string, value: number): void;
  pose(preset: NamedPose): void;
  /** Push the pelvis: an impulse (N s) over PUSH_DURATION along a ground direction (x forward, z right). */
  push(impulse: number, direction: readonly [number, number, number]): void;
  /** The muscles' colour scale was switched. */
  colourScale(scale: ColourScale): void;
}

/** Where a note shows: under Copy link and Reset all, the patterns' buttons, or the named poses' buttons. */
export type NoteSite = 'top' | 'patterns' | 'pose';

export class Panel {
  private readonly gui: GUI;
  private readonly values: Record<string, number> = {};
  private readonly controllers = new Map<string, Controller>();
  private readonly folders: { gui: GUI; muscles: string[] }[] = [];
  private readonly regions: GUI[] = [];
  private readonly known: ReadonlySet<string>;
  private readonly sim: {
    speed: number;
    pelvis: string;
    preset: string;
    activationDynamics: boolean;
    muscleModel: string;
    feet: string;
    stride: number;
    balance: string;
  };
  private readonly presetNote: HTMLElement;
  private readonly simControllers: Controller[] = [];
  private readonly strideController: Controller;
  private readonly balanceController: Controller;
  private readonly balanceNote: HTMLElement;
  private readonly playButton: Controller;
  private readonly note: HTMLElement;
  /** The element each NoteSite's note goes after (set as the folders are built). */
  private readonly noteSites: Record<NoteSite, Element | null>;
  private readonly options = { filter: '', mirror: false };
  private paused = false;
  private selected: string | null = null;
  private readonly pose = { enabled: false };
  private readonly pushSize = { impulse: DEFAULT_PUSH_IMPULSE };
  private readonly pushControllers: Controller[] = [];
  private readonly poseToggle: Controller;
  /** Target slider values, deg, by coordinate. */
  private readonly targetValues: Record<string, number> = {};
  private readonly targetControllers = new Map<string, Controller>();
  private readonly poseControllers: Controller[] = [];
  /** Coordinates with a target set: the other sliders follow the body. */
  private targetsSet: ReadonlySet<string> = new Set();
  private readonly viewState = { simple: false };
  private simpleToggle: Controller | null = null;
  private readonly colour = { colourBlind: false };
  private readonly colourToggle: Controller;
  /** The scale's key: a gradient from rest to full activation. */
  private readonly colourKey: HTMLElement;

  constructor(
    container: HTMLElement,
    model: Model,
    config: SimConfig,
    speed: number,
    private readonly actions: PanelActions,
    poseCoordinates: readonly PoseCoordinate[] = [],
  ) {
    this.gui = new GUI({ container, title: 'musclepose', injectStyles: false });
    this.known = new Set(model.muscles.map((m) => m.name));
    const labels = new Map(model.muscles.map((m) => [m.name, m.label]));

    const top = {
      copyLink: () => actions.copyLink(),
      resetAll: () => actions.resetAll(),
    };
    this.gui.add(top, 'copyLink').name('Copy link');
    const resetAll = this.gui.add(top, 'resetAll').name('Reset all');
    // One click from the seed's red-to-green to a scale red-green colour-blind users can read.
    this.colourToggle = this.gui
      .add(this.colour, 'colourBlind')
      .name('Colour-blind safe colours')
      .onChange((on: boolean) => {
        this.showColourKey();
        actions.colourScale(on ? 'cb' : 'seed');
      });
    this.colourToggle.domElement.dataset.role = 'colour-scale';
    this.colourKey = container.ownerDocument.createElement('div');
    this.colourKey.className = 'colour-key';
    this.colourKey.dataset.testid = 'colour-key';
    const keyBar = container.ownerDocument.createElement('span');
    keyBar.className = 'colour-key-bar';
    const keyText = (text: string) => {
      const t = container.ownerDocument.createElement('span');
      t.textContent = text;
      return t;
    };
    this.colourKey.append(keyText('activation 0'), keyBar, keyText('1'));
    this.colourToggle.domElement.after(this.colourKey);
    this.showColourKey();

    const patterns = this.gui.addFolder('Patterns');
    for (const p of EXCITATION_PATTERNS) {
      patterns
        .add({ run: () => actions.pattern(p) }, 'run')
        .name(p.label)
        .domElement.setAttribute('data-pattern', p.id);
    }
    this.note = container.ownerDocument.createElement('p');
    this.note.className = 'pattern-note';
    this.note.dataset.role = 'note';
    const lastPattern = patterns.$children.lastElementChild;
    patterns.$children.append(this.note);
    this.noteSites = { top: resetAll.domElement, patterns: lastPattern, pose: null };

    const sim = this.gui.addFolder('Simulation');
    this.sim = { speed, ...config, stride: config.stride ?? 0, balance: config.balance ?? DEFAULT_BALANCE };
    const controls = {
      play: () => actions.pause(!this.paused),
      step: () => actions.step(),
      restart: () => actions.restart(),
    };
    this.playButton = sim.add(controls, 'play').name('Pause');
    sim.add(controls, 'step').name('Single step');
    sim.add(controls, 'restart').name('Restart (t = 0)');
    sim
      .add(this.sim, 'speed', 0.05, 2, 0.05)
      .name('Speed')
      .onChange((v: number) => actions.speed(v));
    const emitConfig = () => {
      this.showPresetNote();
      this.showBalanceNote();
      actions.config({
        pelvis: this.sim.pelvis as SimConfig['pelvis'],
        preset: this.sim.preset as SimConfig['preset'],
        activationDynamics: this.sim.activationDynamics,
        muscleModel: this.sim.muscleModel as SimConfig['muscleModel'],
        feet: this.sim.feet as Feet,
        ...(this.sim.stride === 0 ? {} : { stride: this.sim.stride }),
        ...(this.sim.balance === DEFAULT_BALANCE ? {} : { balance: this.sim.balance as Balance }),
      });
    };
    this.simControllers.push(
      sim
        .add(this.sim, 'pelvis', [...PELVIS_MODES])
        .name('Pelvis')
        .onChange(emitConfig),
      sim
        .add(this.sim, 'feet', Object.fromEntries(FEET.map((f) => [FEET_LABELS[f], f])))
        .name('Feet')
        .onChange(emitConfig),
      sim
        .add(this.sim, 'preset', [...PRESETS])
        .name('Constants')
        .onChange(emitConfig),
      sim.add(this.sim, 'activationDynamics').name('Activation dynamics').onChange(emitConfig),
      sim
        .add(this.sim, 'muscleModel', [...MUSCLE_MODELS])
        .name('Muscle model')
        .onChange(emitConfig),
    );
    this.simControllers.at(-1)!.domElement.dataset.role = 'muscle-model';
    this.simControllers[0]!.domElement.dataset.role = 'pelvis';
    this.simControllers[1]!.domElement.dataset.role = 'feet';
    // Standing, the right foot this far ahead of the left (m; negative: the left ahead): a new run when let go.
    this.strideController = sim
      .add(this.sim, 'stride', -MAX_STRIDE, MAX_STRIDE, STRIDE_STEP)
      .name('Stride (m, right ahead)')
      .onFinishChange(emitConfig);
    this.strideController.domElement.dataset.role = 'stride';
    this.strideController.enable(config.pelvis === 'free');
    this.simControllers.push(this.strideController);
    // Standing, which controller balances the body (a new run when changed).
    this.balanceController = sim
      .add(this.sim, 'balance', Object.fromEntries(BALANCES.map((b) => [BALANCE_LABELS[b], b])))
      .name('Balance')
      .onChange(emitConfig);
    this.balanceController.domElement.dataset.role = 'balance';
    this.balanceController.enable(config.pelvis === 'free');
    this.simControllers.push(this.balanceController);
    this.balanceNote = container.ownerDocument.createElement('p');
    this.balanceNote.className = 'pattern-note';
    this.balanceNote.dataset.role = 'balance-note';
    sim.$children.append(this.balanceNote);
    // The seed preset's Table 1 constants and section 4.1 rules are Thelen's: say what they reach.
    this.presetNote = container.ownerDocument.createElement('p');
    this.presetNote.className = 'pattern-note';
    this.presetNote.dataset.role = 'preset-note';
    sim.$children.append(this.presetNote);
    this.showPresetNote();
    this.showBalanceNote();

    const pose = this.gui.addFolder('Pose');
    pose.domElement.dataset.folder = 'pose';
    this.poseToggle = pose
      .add(this.pose, 'enabled')
      .name('Pose control')
      .onChange((on: boolean) => actions.poseControl(on));
    this.poseToggle.domElement.dataset.role = 'pose-control';
    for (const p of NAMED_POSES) {
      const c = pose.add({ run: () => actions.pose(p) }, 'run').name(p.label);
      c.domElement.dataset.pose = p.id;
      this.poseControllers.push(c);
    }
    this.noteSites.pose = this.poseControllers.at(-1)?.domElement ?? null;
    for (const c of poseCoordinates) {
      this.targetValues[c.name] = 0;
      const slider = pose
        .add(this.targetValues, c.name, toDegrees(c.range[0]), toDegrees(c.range[1]), TARGET_STEP_DEG)
        .name(`${coordinateLabel(c.name)} (deg)`)
        .onChange((deg: number) => actions.target(c.name, quantiseTarget(deg / DEG_PER_RAD)));
      slider.domElement.dataset.target = c.name;
      // The OpenSim name, which the link and the CLI's targets use.
      slider.domElement.title = c.name;
      this.targetControllers.set(c.name, slider);
    }
    pose.close();

    // Pushes at the pelvis (free pelvis only): SCONE's standing-balance perturbation is 15 N s (150 N x 0.1 s).
    const push = this.gui.addFolder('Push');
    push.domElement.dataset.folder = 'push';
    this.pushControllers.push(push.add(this.pushSize, 'impulse', 2.5, 60, 2.5).name('Size (N s)'));
    for (const [label, id, direction] of PUSH_DIRECTIONS) {
      const c = push.add({ run: () => actions.push(this.pushSize.impulse, direction) }, 'run').name(label);
      c.domElement.dataset.push = id;
      this.pushControllers.push(c);
    }
    push.close();

    const muscles = this.gui.addFolder('Muscles');
    muscles
      .add(this.options, 'filter')
      .name('Filter')
      .onChange(() => this.applyFilter());
    muscles.add(this.options, 'mirror').name('Mirror left/right');
    const regionFolders = new Map<string, GUI>();
    for (const plan of folderPlan(model)) {
      let region = regionFolders.get(plan.region);
      if (!region) {
        region = plan.region === plan.title ? muscles : muscles.addFolder(plan.region);
        if (region !== muscles) {
          region.close();
          this.regions.push(region);
        }
        regionFolders.set(plan.region, region);
      }
      const folder = region.addFolder(plan.title);
      folder.close();
      this.folders.push({ gui: folder, muscles: [...plan.muscles] });
      for (const name of plan.muscles) {
        this.values[name] = 0;
        const c = folder
          .add(this.values, name, 0, 1, SLIDER_STEP)
          .name(labels.get(name) ?? name)
          .onChange((v: number) => this.changed(name, v));
        const id = container.ownerDocument.createElement('span');
        id.className = 'muscle-id';
        id.textContent = name;
        c.$name.append(id);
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
    const out: Record<string, number> = { [name]: v };
    const other = this.options.mirror ? mirrorOf(name, this.known) : null;
    if (other) {
      out[other] = v;
      this.values[other] = v;
      this.controllers.get(other)?.updateDisplay();
    }
    this.actions.excitations(out);
    this.actions.select(name);
  }

  /** Shows these excitations (muscles not named at 0) without reporting a change. */
  setExcitations(excitations: Readonly<Record<string, number>>): void {
    for (const [name, c] of this.controllers) {
      const v = excitations[name] ?? 0;
      if (this.values[name] !== v) {
        this.values[name] = v;
        c.updateDisplay();
      }
    }
  }

  setPaused(paused: boolean): void {
    if (paused === this.paused) return;
    this.paused = paused;
    this.playButton.name(paused ? 'Play' : 'Pause');
  }

  private showBalanceNote(): void {
    this.balanceNote.textContent = balanceNote(
      this.sim.balance as Balance,
      this.sim.feet as Feet,
      this.sim.pelvis as SimConfig['pelvis'],
    );
  }

  private showPresetNote(): void {
    this.presetNote.textContent = presetNote(
      this.sim.preset as SimConfig['preset'],
      this.sim.muscleModel as SimConfig['muscleModel'],
    );
  }

  setConfig(config: SimConfig): void {
    Object.assign(this.sim, config);
    this.sim.stride = config.stride ?? 0;
    this.sim.balance = config.balance ?? DEFAULT_BALANCE;
    this.strideController.enable(config.pelvis === 'free');
    this.balanceController.enable(config.pelvis === 'free');
    for (const c of this.simControllers) c.updateDisplay();
    this.showPresetNote();
    this.showBalanceNote();
  }

  /**
   * Shows the pose state: on/off and the set targets (rad) on their sliders, on either pelvis; the pushes only
   * with the pelvis free.
   */
  setPose(targets: Readonly<Record<string, number>> | null, pelvis: SimConfig['pelvis']): void {
    const available = true;
    for (const c of this.pushControllers) c.enable(pelvis === 'free');
    this.pose.enabled = targets !== null;
    this.poseToggle.updateDisplay();
    this.poseToggle.enable(available);
    for (const c of this.poseControllers) c.enable(available);
    this.targetsSet = new Set(Object.keys(targets ?? {}));
    for (const [name, c] of this.targetControllers) {
      c.enable(available);
      const q = targets?.[name];
      if (q !== undefined) this.showTarget(name, q);
    }
  }

  /** Sliders of coordinates without a target follow the body (layout order names, values in rad). */
  followCoordinates(names: readonly string[], values: ArrayLike<number>): void {
    names.forEach((name, i) => {
      if (this.targetControllers.has(name) && !this.targetsSet.has(name)) this.showTarget(name, values[i]!);
    });
  }

  private showTarget(name: string, q: number): void {
    const deg = Math.round(toDegrees(q) / TARGET_STEP_DEG) * TARGET_STEP_DEG + 0;
    if (this.targetValues[name] === deg) return;
    this.targetValues[name] = deg;
    this.targetControllers.get(name)?.updateDisplay();
  }

  /** Shows this colour scale without reporting a change. */
  setColourScale(scale: ColourScale): void {
    this.colour.colourBlind = scale === 'cb';
    this.colourToggle.updateDisplay();
    this.showColourKey();
  }

  private showColourKey(): void {
    const scale: ColourScale = this.colour.colourBlind ? 'cb' : 'seed';
    this.colourKey.dataset.scale = scale;
    const bar = this.colourKey.querySelector<HTMLElement>('.colour-key-bar');
    if (bar) bar.style.background = scaleGradient(scale);
  }

  /** Hides the panel (while a loaded model's own panel stands in for it) or shows it again. */
  setHidden(hidden: boolean): void {
    // lil-gui's sheet sets display on .lil-gui, which the hidden attribute alone does not override.
    this.gui.domElement.style.display = hidden ? 'none' : '';
  }

  /**
   * Shows a note: by the control that made it when `site` is given (the top's Copy link, a pattern, a named pose or
   * target), where the last one was when not (a notice of the controller's, a load that failed).
   */
  setNote(text: string, site?: NoteSite): void {
    this.note.textContent = text;
    const after = site === undefined ? null : this.noteSites[site];
    if (after && after.nextElementSibling !== this.note) after.after(this.note);
  }

  /** Marks the selected muscle's row, opening its folders and scrolling it into view. */
  setSelected(name: string | null): void {
    if (this.selected) this.controllers.get(this.selected)?.domElement.classList.remove('selected');
    this.selected = name;
    if (!name) return;
    const c = this.controllers.get(name);
    if (!c) return;
    c.domElement.classList.add('selected');
    for (let g: GUI | undefined = c.parent; g; g = g.parent) g.open();
    c.domElement.scrollIntoView({ block: 'nearest' });
  }

  private applyFilter(): void {
    const text = this.options.filter.trim().toLowerCase();
    for (const f of this.folders) {
      let any = false;
      for (const name of f.muscles) {
        const c = this.controllers.get(name)!;
        const match =
          text === '' || name.toLowerCase().includes(text) || c._name.toLowerCase().includes(text);
        c.show(match);
        any ||= match;
      }
      f.gui.show(any);
      if (text !== '' && any) f.gui.open();
    }
    for (const r of this.regions) {
      const visible = r.folders.some((f) => !f._hidden);
      r.show(visible);
      if (text !== '' && visible) r.open();
    }
  }

  /**
   * The View folder, first after the top buttons: the simple view (the capsules instead of the bones) and a
   * reset of the camera.
   */
  addView(simple: boolean, actions: { simple(on: boolean): void; resetView(): void }): void {
    const view = this.gui.addFolder('View');
    view.domElement.dataset.folder = 'view';
    this.viewState.simple = simple;
    this.simpleToggle = view
      .add(this.viewState, 'simple')
      .name('Simple (capsules)')
      .onChange((on: boolean) => actions.simple(on));
    this.simpleToggle.domElement.dataset.role = 'simple-view';
    view.add({ reset: () => actions.resetView() }, 'reset').name('Reset view').domElement.dataset.role =
      'reset-view';
    const first = this.gui.folders[0];
    if (first && first !== view) this.gui.$children.insertBefore(view.domElement, first.domElement);
  }

  /** A closed folder of the panel for another part of the page to fill (export.ts), marked data-folder=`key`. */
  addFolder(title: string, key: string): GUI {
    const folder = this.gui.addFolder(title);
    folder.domElement.dataset.folder = key;
    folder.close();
    return folder;
  }

  /** The About folder, last and closed: one paragraph an entry, with its link. */
  addAbout(entries: readonly { readonly text: string; readonly link?: string }[]): void {
    const about = this.gui.addFolder('About');
    about.domElement.dataset.folder = 'about';
    const doc = about.domElement.ownerDocument;
    for (const e of entries) {
      const p = doc.createElement('p');
      p.className = 'pattern-note';
      p.textContent = `${e.text} `;
      if (e.link) {
        const a = doc.createElement('a');
        a.href = e.link;
        a.textContent = e.link;
        a.target = '_blank';
        a.rel = 'noopener';
        p.append(a);
      }
      about.$children.append(p);
    }
    about.close();
  }

  setSimple(simple: boolean): void {
    this.viewState.simple = simple;
    this.simpleToggle?.updateDisplay();
  }

  dispose(): void {
    this.gui.destroy();
  }
}

/** The Balance control's choices as people read them. */
export const BALANCE_LABELS: Readonly<Record<Balance, string>> = {
  stance: 'quasi-static stance',
  qp: 'whole-body QP',
};

/** The Feet control's choices as people read them. */
export const FEET_LABELS: Readonly<Record<Feet, string>> = {
  hinge: 'one-axis ankle',
  subtalar: 'ankle + subtalar',
};

const MUSCLE_MODEL_LABELS: Readonly<Record<SimConfig['muscleModel'], string>> = {
  thelen: 'Thelen 2003',
  millard: 'Millard 2012',
  degroote: 'De Groote 2016',
};

/**
 * What the preset sets under a muscle model: the body's mass and gravity for every model; the seed's Table 1
 * muscle constants and section 4.1 rules for Thelen only.
 */
export function presetNote(preset: SimConfig['preset'], muscleModel: SimConfig['muscleModel']): string {
  const label = MUSCLE_MODEL_LABELS[muscleModel];
  if (preset === 'opensim') {
    return `OpenSim preset: gait2392's 75.16 kg, g 9.80665; ${label} muscles as OpenSim 4.6 runs them. (The seed preset's section 4.1 rules apply to Thelen only.)`;
  }
  return muscleModel === 'thelen'
    ? "Seed preset: 86 kg, g 9.81, the report's Table 1 muscle constants and section 4.1 rules (these apply to Thelen only)."
    : `Seed preset: 86 kg, g 9.81. Its Table 1 constants and section 4.1 rules apply to Thelen only: ${label} muscles run as OpenSim 4.6 runs them.`;
}
