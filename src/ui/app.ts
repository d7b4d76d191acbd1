// The app: the pose state (what the URL holds), the worker, the scene, the panel, readouts and plots, wired
// together. One animation-frame loop draws the newest frame and hands its buffers back to the worker.
// lil-gui's package exports no CSS entry; the panel is built with injectStyles: false, so its sheet comes from here.
import '../../node_modules/lil-gui/dist/lil-gui.css';
import './style.css';
import {
  B_COM,
  DEFAULT_BALANCE,
  type Feet,
  M_ACTIVATION,
  M_EXCITATION,
  M_FIBER_LENGTH,
  M_FORCE,
  MAX_MODEL_CHARS,
  MAX_MOTION_CHARS,
  type ModelInfo,
  MUSCLE_STRIDE,
  type PelvisMode,
  type RunSpec,
  type SimConfig,
  type SimLayout,
} from '../host/protocol.ts';
import { attachedMeshes } from '../model/mesh/attached.ts';
import type { BoneAsset } from '../model/mesh/boneAsset.ts';
import { contactMeshFiles } from '../model/mesh/contactMesh.ts';
import { replaceMusclesWithDeGroote } from '../model/muscle/degroote/convert.ts';
import { muscleParams } from '../model/muscle/params.ts';
import { type PoseCoordinate, poseCoordinates } from '../model/ragdoll/poseCoordinates.ts';
import { buildRagdollSpec, type RagdollSpec } from '../model/ragdoll/spec.ts';
import type { AnyModel, DeGrooteMuscle, MillardMuscle, Model } from '../model/schema.ts';
import { ABOUT } from './about.ts';
import type { ColourScale } from './colour.ts';
import { muscleCurves } from './curves.ts';
import { Exporter } from './export.ts';
import { onSubtalarFeet, subtalarBones } from './feet.ts';
import { DRAWER_QUERY, Drawer } from './layout.ts';
import { baseName, MESH_EXTENSIONS, sortFiles } from './modelFolders.ts';
import { ModelLoader, ModelPanel, ModelReadouts, modelSummary } from './modelPanel.ts';
import { Panel, PUSH_DURATION } from './panel.ts';
import { Plots } from './plots.ts';
import { namedPoseOf, noticeOnFeet, poseNote } from './poses.ts';
import { Readouts, SUBTALAR_ROW } from './readouts.ts';
import { loadBones } from './scene/bones.ts';
import { ghostPoses } from './scene/ghostPose.ts';
import { modelBodies } from './scene/modelBodies.ts';
import { SceneView } from './scene/view.ts';
import { DEFAULT_SPEED, SimClient } from './simClient.ts';
import { SAMPLE_MOTION, Timeline } from './timeline.ts';
import {
  type CameraState,
  configOf,
  type Decoded,
  decodeHash,
  encodeHash,
  quantiseExcitation,
  runOf,
  type UrlState,
} from './urlState.ts';

/** Most URL warnings listed; the rest are counted. */
const MAX_WARNINGS_SHOWN = 12;
/** Mesh files that could not be read named in the model's status line; the rest are counted. */
const MESH_FAILURES_SAID = 3;
/** The URL is rewritten at most this often while the user drags (ms). */
const URL_THROTTLE_MS = 250;
/**
 * Each plot redraws at most this often (ms); the four take turns, one a frame at most. A chart's redraw cost
 * about 15 ms of the browser's raster threads in software rendering (scripts/bench-app.ts measured).
 */
const PLOT_INTERVAL_MS = 200;
/** The readouts' text changes at most this often (ms); their data-value attributes follow every frame. */
const READOUT_TEXT_MS = 100;
/** The panel follows the live values (pose sliders, the controller's excitations) at most this often (ms). */
const FOLLOW_INTERVAL_MS = 100;

export interface AppElements {
  readonly viewport: HTMLElement;
  readonly panel: HTMLElement;
  readonly side: HTMLElement;
  /** The layout's grid (#app): it carries the drawer's state, `data-panel`. */
  readonly root: HTMLElement;
  /** The drawer's open / close button (shown where the panel is a drawer or a bottom sheet). */
  readonly panelToggle: HTMLButtonElement;
  readonly tooltip: HTMLElement;
  readonly warnings: HTMLElement;
  readonly failure: HTMLElement;
}

export class App {
  private state: UrlState;
  private client: SimClient;
  private readonly view: SceneView;
  private readonly panel: Panel;
  private readonly readouts: Readouts;
  private readonly plots: Plots;
  private readonly drawer: Drawer;
  /** The motion bar: open, play, scrub a motion (the worker plays it). */
  private readonly timeline: Timeline;
  /** The running model's muscles (gait2392's, or a loaded model's) and their labels. */
  private names: readonly string[];
  private labels: ReadonlyMap<string, string>;
  /** gait2392's muscles: what the link's excitations name. */
  private readonly ragdollNames: readonly string[];
  /** The file button and the loaded model's status line. */
  private readonly loader: ModelLoader;
  /** The files of the model the worker was last asked to open (its text, its meshes by base name). */
  private pendingModel: {
    readonly text: string;
    readonly meshes: ReadonlyMap<string, () => Promise<Uint8Array | null>>;
  } | null = null;
  /** The loaded model while one runs (null: gait2392 on the ragdoll). */
  private loaded: {
    readonly info: ModelInfo;
    readonly panel: ModelPanel;
    readouts: ModelReadouts | null;
    asset: BoneAsset | null;
    pelvis: PelvisMode;
    /** gait2392's pelvis mode while the model runs (the link's `pelvis` follows the model's root meanwhile). */
    readonly ragdollPelvis: PelvisMode;
  } | null = null;
  /** gait2392's camera (as viewed and as the link had it) while a model is open: given back when it closes. */
  private beforeModel: { readonly view: CameraState; readonly link: CameraState | null } | null = null;
  /**
   * The page was opened by a link with a camera (`cam=`): a model the link names keeps that camera (a shared
   * link's view of the model) instead of being framed.
   */
  private linkCamera: boolean;
  /** gait2392's bones once loaded (kept while a model is drawn instead). */
  private ragdollBones: BoneAsset | null = null;
  /** The same bones on subtalar feet (feet.ts), made when first drawn there. */
  private subtalarBones: BoneAsset | null = null;
  /** The pose controller's coordinates and ranges (the same list the worker's controller drives). */
  private readonly poseCoordinates: readonly PoseCoordinate[];
  private lastFollow = 0;
  /**
   * The ragdoll's bodies on either feet, for the ghost's forward kinematics (no Rapier: the spec is plain data);
   * the ghost takes the one of the layout drawn.
   */
  private readonly specs: Readonly<Record<Feet, RagdollSpec>>;
  /** The coordinates of the run's first frame: the ghost's pose where no target is set. */
  private startPose: Record<string, number> | null = null;
  private layout: SimLayout | null = null;
  private selected = -1;
  private hovered = { muscle: -1, x: 0, y: 0 };
  /** The last drawn frame's per-muscle floats (the buffers themselves go back to the worker). */
  private muscleValues = new Float32Array(0);
  private speed = DEFAULT_SPEED;
  private raf = 0;
  private urlTimer: ReturnType<typeof setTimeout> | null = null;
  private lastPlot = 0;
  private lastText = 0;
  /** A motion has opened: its first frame frames the body (resetView). */
  private frameMotion = false;
  /** Frames drawn that showed a new simulation frame, since the page opened (the fps readout counts these). */
  private framesShown = 0;
  private rate = { wall: 0, frames: 0, step: -1 };
  private lastStep = -1;
  private firstFrameMarked = false;
  private readonly disposers: (() => void)[] = [];
  /** The model's muscles as replaceMuscles converts them (the 'degroote' muscle model), for the plots. */
  private readonly deGrooteMuscles: readonly DeGrooteMuscle[];

  constructor(
    private readonly doc: Document,
    private readonly model: Model,
    /** gait2392 with Millard2012EquilibriumMuscles (public/muscles-millard.json), for the 'millard' muscle model. */
    private readonly millardModel: AnyModel,
    private readonly el: AppElements,
    /** A worker already sent `init` for `opened` (main.ts does, before this module has loaded). */
    client: SimClient,
    /** The page's hash as decoded when it was opened. */
    opened: Decoded,
  ) {
    this.names = model.muscles.map((m) => m.name);
    this.ragdollNames = this.names;
    this.deGrooteMuscles = replaceMusclesWithDeGroote(model).muscles as DeGrooteMuscle[];
    this.labels = new Map(model.muscles.map((m) => [m.name, m.label]));
    this.specs = {
      hinge: buildRagdollSpec(model),
      subtalar: buildRagdollSpec(model, { subtalar: true }),
    };
    // The targets the page offers: the same on either feet (the subtalars are the balance's).
    this.poseCoordinates = poseCoordinates(model, this.specs.hinge);
    this.state = opened.state;
    this.linkCamera = opened.state.camera !== null;
    this.showWarnings(opened.warnings);

    this.readouts = new Readouts(doc);
    // Where the panel is a drawer (narrow and touch screens) it starts closed and the plots folded: the body first.
    const drawerLayout = (doc.defaultView ?? window).matchMedia(DRAWER_QUERY);
    this.drawer = new Drawer(el.root, el.panelToggle, drawerLayout);
    this.plots = new Plots(doc, !drawerLayout.matches);
    el.side.append(this.readouts.element, this.plots.element);
    this.plots.selectMuscle(null, null);

    this.view = new SceneView(
      el.viewport,
      {
        hover: (muscle, x, y) => {
          this.hovered = { muscle, x, y };
          this.showTooltip();
        },
        pick: (muscle) => this.select(muscle),
        camera: (camera) => {
          this.state = { ...this.state, camera };
          this.writeUrl();
        },
        push: (body, direction, impulse) => this.push(body, direction, impulse),
      },
      this.state.camera,
    );

    this.panel = new Panel(
      el.panel,
      model,
      this.config(),
      this.speed,
      {
        excitations: (values) => {
          // Dragging a muscle while the controller drives them takes over from it, from its excitations.
          const next = this.state.targets !== null ? this.stopPoseControl() : { ...this.state.excitations };
          for (const [name, v] of Object.entries(values)) {
            if (v > 0) next[name] = v;
            else delete next[name];
          }
          this.state = { ...this.state, excitations: next };
          this.client.send({ type: 'setExcitations', excitations: next });
          this.writeUrl();
        },
        select: (name) => this.select(this.names.indexOf(name)),
        resetAll: () => {
          if (this.state.targets !== null) this.stopPoseControl();
          this.setAllExcitations({});
        },
        pattern: (p) => {
          if (this.state.targets !== null) this.stopPoseControl();
          this.setAllExcitations(p.excitations);
          this.panel.setNote(p.note, 'patterns');
        },
        pause: (paused) => {
          if (!paused && this.state.steps !== null) {
            // Running on past the link's stop step: the link no longer describes the motion's end.
            this.state = { ...this.state, steps: null };
            this.writeUrl();
          }
          this.client.send({ type: 'pause', paused });
        },
        step: () => this.client.send({ type: 'step', count: 1 }),
        restart: () => this.client.send({ type: 'restart', run: this.run() }),
        speed: (speed) => {
          this.speed = speed;
          this.client.send({ type: 'speed', speed });
        },
        config: (config) => {
          // A new run: its pushes were the old run's (and the pelvis may be fixed now, where no stride is).
          const stride = config.pelvis === 'free' ? (config.stride ?? 0) : 0;
          const balance = config.pelvis === 'free' ? (config.balance ?? DEFAULT_BALANCE) : DEFAULT_BALANCE;
          this.state = { ...this.state, ...config, stride, balance, pushes: [] };
          this.panel.setConfig(this.config());
          // A named pose's note follows the feet and the pelvis it now runs on.
          const named = namedPoseOf(this.state.targets);
          if (named) this.panel.setNote(poseNote(named, this.state.feet, this.state.pelvis), 'pose');
          this.showPose();
          this.writeUrl();
          this.client.send({ type: 'restart', run: this.run() });
        },
        copyLink: () => this.copyLink(),
        poseControl: (enabled) => {
          if (enabled) {
            // The controller owns the excitations from now on; the link holds the targets instead.
            this.state = { ...this.state, targets: {}, excitations: {} };
            this.client.send({ type: 'poseControl', enabled: true });
            this.showPose();
            this.writeUrl();
          } else {
            this.stopPoseControl();
            this.client.send({ type: 'setExcitations', excitations: this.state.excitations });
          }
        },
        target: (name, value) => {
          const targets = { ...(this.state.targets ?? {}), [name]: value };
          const excitations = this.state.targets === null ? {} : this.state.excitations;
          this.state = { ...this.state, targets, excitations };
          this.client.send({ type: 'setTargets', targets: { [name]: value } });
          this.showPose();
          this.writeUrl();
        },
        push: (impulse, direction) => this.push(0, direction, impulse),
        pose: (p) => {
          // A named pose replays from t = 0, as measured (reach from the start pose) and as its link replays.
          // Standing, a named pose starts from its stride (feet side by side unless it names one).
          const stride = this.state.pelvis === 'free' ? (p.stride ?? 0) : 0;
          // Standing, a pose that needs other feet (One leg: subtalar) runs on them.
          const feet = this.state.pelvis === 'free' ? (p.feet ?? this.state.feet) : this.state.feet;
          this.state = {
            ...this.state,
            feet,
            targets: { ...p.targets },
            excitations: {},
            steps: null,
            pushes: [],
            stride,
          };
          this.panel.setConfig(this.config());
          this.showPose();
          this.panel.setExcitations({});
          this.panel.setNote(poseNote(p, this.state.feet, this.state.pelvis), 'pose');
          this.client.send({ type: 'restart', run: this.run() });
          this.writeUrl();
        },
        colourScale: (scale) => {
          this.state = { ...this.state, colourScale: scale };
          this.showColourScale();
          this.writeUrl();
        },
      },
      this.poseCoordinates,
    );
    this.panel.setExcitations(runOf(this.state).excitations);
    this.showColourScale();
    this.showPose();
    this.view.setSimple(this.state.view === 'simple');
    this.panel.addView(this.state.view === 'simple', {
      simple: (on) => {
        this.state = { ...this.state, view: on ? 'simple' : 'bones' };
        this.view.setSimple(on);
        this.writeUrl();
      },
      resetView: () => this.view.resetView(),
    });
    const exporter = new Exporter(this.panel.addFolder('Export', 'export'), {
      recording: () => this.client.recording(),
      coordinates: model.coordinates,
      statesModel: (config) => ({
        coordinates: model.coordinates,
        muscles:
          config.muscleModel === 'millard'
            ? millardModel.muscles
            : config.muscleModel === 'degroote'
              ? this.deGrooteMuscles
              : model.muscles,
      }),
      canvas: this.view.renderer.domElement,
      drawNow: () => this.view.drawNow(),
    });
    this.disposers.push(() => exporter.dispose());
    this.panel.addAbout(ABOUT);

    this.timeline = new Timeline(doc, {
      open: (file) => this.openMotionFile(file),
      sample: () => this.openMotionUrl(SAMPLE_MOTION),
      play: (playing) => this.client.send({ type: 'playback', playing }),
      seek: (time) => this.client.send({ type: 'playback', time }),
      speed: (speed) => this.client.send({ type: 'playback', speed }),
      loop: (loop) => this.client.send({ type: 'playback', loop }),
      close: () => {
        this.client.send({ type: 'closeMotion' });
        this.timeline.closed();
        this.state = { ...this.state, motion: null };
        this.writeUrl();
      },
    });
    el.viewport.append(this.timeline.element);
    this.loader = new ModelLoader(doc, (files) =>
      this.openModelFiles(files.map((f) => ({ file: f, path: f.name }))),
    );
    el.panel.prepend(this.loader.element);
    // A motion file dropped anywhere on the page opens like the file button's; an .osim (or a folder holding one,
    // or meshes) like the model file button's.
    const onDragOver = (e: DragEvent) => {
      if (e.dataTransfer?.types.includes('Files')) e.preventDefault();
    };
    const onDrop = (e: DragEvent) => {
      const transfer = e.dataTransfer;
      const file = transfer?.files[0];
      if (!transfer || !file) return;
      e.preventDefault();
      const entries = [...transfer.items].map((i) => i.webkitGetAsEntry?.() ?? null);
      const isModel = (name: string) =>
        [...MESH_EXTENSIONS, '.osim'].some((x) => name.toLowerCase().endsWith(x));
      if (entries.some((en) => en?.isDirectory) || [...transfer.files].some((f) => isModel(f.name))) {
        void droppedFiles(transfer, entries).then(
          (files) => this.openModelFiles(files),
          (err: unknown) => this.loader.say(`The dropped files could not be read: ${String(err)}`, 'error'),
        );
        return;
      }
      this.openMotionFile(file);
    };
    doc.addEventListener('dragover', onDragOver);
    doc.addEventListener('drop', onDrop);
    this.disposers.push(() => {
      doc.removeEventListener('dragover', onDragOver);
      doc.removeEventListener('drop', onDrop);
    });

    const onHash = () => this.openHash();
    doc.defaultView?.addEventListener('hashchange', onHash);
    this.disposers.push(() => doc.defaultView?.removeEventListener('hashchange', onHash));

    const restart = el.failure.querySelector('button');
    const onRestart = () => this.restartWorker();
    restart?.addEventListener('click', onRestart);
    this.disposers.push(() => restart?.removeEventListener('click', onRestart));
    const dismiss = el.warnings.querySelector('button');
    const onDismiss = () => {
      el.warnings.hidden = true;
    };
    dismiss?.addEventListener('click', onDismiss);
    this.disposers.push(() => dismiss?.removeEventListener('click', onDismiss));

    this.view.warmUp();
    // Last: a layout that arrived while this code loaded is handed over at once, to a complete app.
    this.client = this.attach(client);
    this.writeUrlNow();
    if (this.state.motion !== null) this.openMotionUrl(this.state.motion);
    if (this.state.model !== null) this.openModelUrl(this.state.model);
    const loop = (now: number) => {
      this.raf = requestAnimationFrame(loop);
      this.draw(now);
    };
    this.raf = requestAnimationFrame(loop);
  }

  /** Pushes body `body` (layout order) along a ground direction with an impulse (N s) over PUSH_DURATION. */
  private push(body: number, direction: readonly [number, number, number], impulse: number): void {
    const name = this.layout?.bodies[body]?.name;
    if (name === undefined) return;
    const f = impulse / PUSH_DURATION;
    this.client.send({
      type: 'push',
      body: name,
      force: [f * direction[0], f * direction[1], f * direction[2]],
      duration: PUSH_DURATION,
    });
  }

  private config(): SimConfig {
    return configOf(this.state);
  }

  private run(): RunSpec {
    return runOf(this.state);
  }

  private attach(client: SimClient): SimClient {
    client.listen({
      ready: (layout) => this.onReady(layout),
      error: (message, stack) => this.showFailure(message, stack),
      rejected: (message) => this.showWarnings([`The simulation refused a message and runs on: ${message}`]),
      pushed: (push) => {
        // The link replays the push at its step.
        this.state = { ...this.state, pushes: [...this.state.pushes, push] };
        this.writeUrl();
      },
      notice: (message) => this.panel.setNote(noticeOnFeet(message ?? '', this.state.feet)),
      motion: (info) => {
        this.timeline.setMotion(info);
        this.frameMotion = true;
      },
      model: (info) => this.onModel(info),
      modelRefused: (message) => {
        this.pendingModel = null;
        this.loader.say(`The model was not opened (what ran runs on): ${message}`, 'error');
      },
      diverged: (message) =>
        this.loader.say(
          `The model's simulation stopped, paused where it was (close the model to go back): ${message}`,
          'error',
        ),
      motionRefused: (message) =>
        this.timeline.setError(`The motion was not opened (the simulation runs on): ${message}`),
    });
    return client;
  }

  /** A motion file from the file button or a drop: read here, read and played by the worker. */
  private openMotionFile(file: File): void {
    // The link cannot hold a local file: it no longer names the motion on screen.
    this.state = { ...this.state, motion: null };
    this.writeUrl();
    if (file.size > MAX_MOTION_CHARS) {
      this.timeline.setError(
        `${file.name}: ${file.size} bytes is more than a motion file may be (${MAX_MOTION_CHARS}); not opened`,
      );
      return;
    }
    this.timeline.setNote(`Reading ${file.name}…`);
    file.text().then(
      (text) => this.client.send({ type: 'motion', text, name: file.name }),
      (e: unknown) =>
        this.timeline.setError(
          `${file.name} could not be read: ${e instanceof Error ? e.message : String(e)}`,
        ),
    );
  }

  /** A motion by URL (the link's `motion=`, or the sample): fetched here (same origin, or CORS). */
  private openMotionUrl(url: string): void {
    this.state = { ...this.state, motion: url };
    this.writeUrl();
    this.timeline.setNote(`Fetching ${url}…`);
    const name = url.split(/[?#]/)[0]!.split('/').pop() || url;
    let href: URL;
    try {
      href = new URL(url, this.doc.baseURI);
    } catch {
      this.timeline.setError(`motion=${url} is not a URL; nothing opened`);
      return;
    }
    fetch(href)
      .then(async (response) => {
        if (!response.ok) throw new Error(`HTTP ${response.status} ${response.statusText}`.trim());
        // A server that answers every path with its web page (a missing file on a single-page host).
        const type = response.headers.get('content-type') ?? '';
        if (/text\/html/i.test(type))
          throw new Error(`the server sent a web page (${type}), not a motion file`);
        const text = await response.text();
        if (text.length > MAX_MOTION_CHARS) {
          throw new Error(
            `${text.length} characters is more than a motion file may be (${MAX_MOTION_CHARS})`,
          );
        }
        this.client.send({ type: 'motion', text, name });
      })
      .catch((e: unknown) => {
        const why =
          e instanceof TypeError
            ? 'it could not be fetched (no such server, a network error, or a server that does not allow cross-origin requests)'
            : e instanceof Error
              ? e.message
              : String(e);
        this.timeline.setError(`The motion ${url} was not opened (the simulation runs on): ${why}`);
      });
  }

  private restartWorker(): void {
    this.client.terminate();
    this.el.failure.hidden = true;
    // The new worker starts without the motion.
    this.timeline.closed();
    const client = new SimClient();
    client.send({
      type: 'init',
      model: this.model,
      millardModel: this.millardModel,
      run: this.run(),
      paused: false,
      speed: this.speed,
    });
    this.client = this.attach(client);
  }

  /** A new hash typed or pasted into the address bar: open it like a fresh link. */
  private openHash(): void {
    const decoded = decodeHash(this.doc.location.hash, this.ragdollNames, this.poseCoordinates);
    this.state = decoded.state;
    // The view keeps its camera over a link typed in: a model it names is framed.
    this.linkCamera = false;
    // A new link runs gait2392 from t = 0, or opens the model it names.
    if (this.loaded) this.client.send({ type: 'closeModel' });
    this.showWarnings(decoded.warnings);
    // gait2392's panel: its excitations (a model link's are the model's).
    this.panel.setExcitations(runOf(this.state).excitations);
    this.panel.setConfig(this.config());
    this.showPose();
    this.view.setSimple(this.state.view === 'simple');
    this.panel.setSimple(this.state.view === 'simple');
    this.showColourScale();
    this.client.send({ type: 'restart', run: this.run() });
    this.writeUrlNow();
    if (this.state.motion !== null) this.openMotionUrl(this.state.motion);
    else if (this.timeline.isOpen) {
      // A link without a motion: the body is the simulation's again.
      this.client.send({ type: 'closeMotion' });
      this.timeline.closed();
    }
    if (this.state.model !== null) this.openModelUrl(this.state.model);
  }

  /** The state's colour scale on the muscle lines (redrawn now, paused or not), the panel and the page. */
  private showColourScale(): void {
    const scale: ColourScale = this.state.colourScale;
    this.view.setColourScale(scale);
    this.panel.setColourScale(scale);
    this.el.viewport.dataset.colourScale = scale;
  }

  /** The pose state on the panel and, as the ghost, in the scene. */
  private showPose(): void {
    this.panel.setPose(this.state.targets, this.state.pelvis);
    const targets = this.state.targets;
    const spec = this.specs[this.layout && onSubtalarFeet(this.layout.bodies) ? 'subtalar' : 'hinge'];
    this.view.setGhost(
      targets !== null && this.startPose !== null
        ? ghostPoses(this.model, spec, this.startPose, targets, undefined, this.state.pelvis === 'free')
        : null,
    );
  }

  /**
   * Pose control off (in the state, on the panel and in the worker), the excitations kept where the controller
   * left them (the last frame's, quantised as the panel keeps them); returns those excitations.
   */
  private stopPoseControl(): Record<string, number> {
    const live = this.liveExcitations();
    this.state = { ...this.state, targets: null, excitations: live };
    this.client.send({ type: 'poseControl', enabled: false });
    this.showPose();
    this.panel.setExcitations(live);
    this.writeUrl();
    return { ...live };
  }

  /** The last drawn frame's excitations, quantised as the panel keeps them, zeros left out. */
  private liveExcitations(): Record<string, number> {
    const out: Record<string, number> = {};
    if (this.muscleValues.length !== MUSCLE_STRIDE * this.names.length) return out;
    this.names.forEach((name, i) => {
      const e = quantiseExcitation(this.muscleValues[MUSCLE_STRIDE * i + M_EXCITATION]!);
      if (e > 0) out[name] = e;
    });
    return out;
  }

  private setAllExcitations(excitations: Readonly<Record<string, number>>): void {
    this.state = { ...this.state, excitations: { ...excitations } };
    this.panel.setExcitations(this.state.excitations);
    this.client.send({ type: 'setExcitations', excitations: this.state.excitations });
    this.writeUrl();
  }

  private onReady(layout: SimLayout): void {
    performance.mark('musclepose:ready');
    const sameMuscles =
      layout.muscles.length === this.names.length && layout.muscles.every((m, i) => m === this.names[i]);
    if (!sameMuscles) throw new Error('the worker and the page disagree on the muscles');
    this.layout = layout;
    // The bench holds gait2392's pelvis; a loaded model's held root has none.
    this.view.setLayout(layout, { bench: !this.loaded, frameMuscles: Boolean(this.loaded) });
    this.startPose = null;
    this.plots.setCoordinates(layout.coordinates, this.loaded?.info ?? null);
    this.readouts.setStep(layout.dt);
    this.readouts.showSubtalar(!this.loaded && layout.coordinates.includes(SUBTALAR_ROW[1]));
    this.muscleValues = new Float32Array(MUSCLE_STRIDE * layout.muscles.length);
    if (this.loaded) this.showModelReadouts(this.loaded.info, layout);
    this.view.setBones(this.loaded ? this.loaded.asset : this.ragdollBonesFor(layout));
    this.view.setSelected(this.selected);
    this.select(this.selected);
  }

  /** The loaded model's coordinate readouts in place of gait2392's table. */
  private showModelReadouts(info: ModelInfo, layout: SimLayout): void {
    const loaded = this.loaded!;
    loaded.readouts?.element.remove();
    const readouts = new ModelReadouts(this.doc, info, layout.coordinates);
    const table = this.readouts.element.querySelector('table');
    if (table) table.hidden = true;
    this.readouts.element.prepend(readouts.element);
    loaded.readouts = readouts;
  }

  /** The files the user picked or dropped: one .osim and its meshes (read here, simulated by the worker). */
  private openModelFiles(files: readonly { file: File; path: string }[]): void {
    const sorted = sortFiles(files, (f) => f.path);
    const meshes = new Map(
      [...sorted.meshes].map(([name, f]) => [name, async () => new Uint8Array(await f.file.arrayBuffer())]),
    );
    if (!sorted.model) {
      this.loader.say(
        sorted.problems.length > 0
          ? sorted.problems.join('; ')
          : 'No .osim file among the files: nothing opened',
        'error',
      );
      return;
    }
    const file = sorted.model.file;
    if (file.size > MAX_MODEL_CHARS) {
      this.loader.say(
        `${file.name}: ${file.size} bytes is more than a model file may be; not opened`,
        'error',
      );
      return;
    }
    this.loader.say(
      `Opening ${file.name}…${sorted.problems.length > 0 ? ` (${sorted.problems.join('; ')})` : ''}`,
    );
    // The link cannot hold a local file.
    this.state = { ...this.state, model: null, controls: {} };
    this.writeUrl();
    file.text().then(
      (text) => this.sendModel(text, file.name, meshes),
      (e: unknown) => this.loader.say(`${file.name} could not be read: ${String(e)}`, 'error'),
    );
  }

  /** A model by URL (the link's `model=`): fetched here (same origin, or CORS), its meshes beside it. */
  private openModelUrl(url: string): void {
    let base: URL;
    try {
      base = new URL(url, this.doc.baseURI);
    } catch {
      this.loader.say(`model=${url} is not a URL; nothing opened`, 'error');
      return;
    }
    const name = baseName(base.pathname) || url;
    this.loader.say(`Fetching ${url}…`);
    // A mesh that is not there is not supplied: a 404, or the HTML page a single-page host answers any path with
    // (vite preview and many static hosts send their index.html with 200); any other failure is said.
    const bytes = async (u: URL) => {
      const r = await fetch(u);
      if (r.status === 404 || (r.headers.get('content-type') ?? '').startsWith('text/html')) return null;
      if (!r.ok) throw new Error(`${u.href}: HTTP ${r.status}`);
      return new Uint8Array(await r.arrayBuffer());
    };
    fetch(base)
      .then(async (r) => {
        if (!r.ok) throw new Error(`HTTP ${r.status} ${r.statusText}`.trim());
        return r.text();
      })
      .then(
        (text) => {
          // Its meshes: in a Geometry folder beside it (OpenSim's layout), else beside it.
          let named: string[] = contactMeshFiles(text).map(baseName);
          try {
            named = [...new Set([...named, ...attachedMeshes(text).map((m) => baseName(m.file))])];
          } catch {
            // The worker's reader names what is wrong with the file.
          }
          const meshes = new Map(
            named.map((n) => [
              n,
              async () =>
                (await bytes(new URL(`Geometry/${n}`, base)).catch(() => null)) ?? bytes(new URL(n, base)),
            ]),
          );
          this.sendModel(text, name, meshes);
        },
        (e: unknown) =>
          this.loader.say(
            `The model ${url} could not be fetched (the simulation runs on): ${e instanceof Error ? e.message : String(e)}`,
            'error',
          ),
      );
  }

  private sendModel(
    text: string,
    name: string,
    meshes: ReadonlyMap<string, () => Promise<Uint8Array | null>>,
  ): void {
    if (text.length > MAX_MODEL_CHARS) {
      this.loader.say(
        `${name}: ${text.length} characters is more than a model file may be; not opened`,
        'error',
      );
      return;
    }
    this.pendingModel = { text, meshes };
    const pending = this.pendingModel;
    // A link's model starts with the link's excitations (the worker says which muscles it lacks) and stops at
    // its `steps=`, as gait2392's run does.
    const linked = this.state.model !== null;
    const excitations = linked ? this.state.excitations : {};
    const controls = linked ? this.state.controls : {};
    const stopAt = linked ? this.state.steps : null;
    // Its ContactMeshes' files go with it (the worker reads them; one missing is its refusal's reason).
    const files = contactMeshFiles(text).map(baseName);
    void Promise.all(
      files.map(
        async (f) =>
          [
            f,
            (await meshes
              .get(f)?.()
              .catch(() => null)) ?? null,
          ] as const,
      ),
    ).then((loaded) => {
      // Another model was sent meanwhile.
      if (this.pendingModel !== pending) return;
      const contactMeshes = Object.fromEntries(
        loaded.filter((e): e is [string, Uint8Array] => e[1] !== null),
      );
      this.client.send({
        type: 'openModel',
        text,
        name,
        pelvis: this.state.pelvis,
        excitations,
        controls,
        stopAt,
        ...(files.length > 0 ? { contactMeshes } : {}),
      });
    });
  }

  /** The worker opened a model (its layout follows) or closed it (null). */
  private onModel(info: ModelInfo | null): void {
    // A restart of the open model (no files pending) keeps its sliders.
    const before = this.loaded
      ? {
          excitations: this.loaded.panel.excitations(),
          controls: this.loaded.panel.controls(),
          ragdollPelvis: this.loaded.ragdollPelvis,
        }
      : null;
    this.loaded?.panel.dispose();
    this.loaded?.readouts?.element.remove();
    this.loaded = null;
    this.selected = -1;
    if (!info) {
      this.panel.setHidden(false);
      const table = this.readouts.element.querySelector('table');
      if (table) table.hidden = false;
      this.names = this.ragdollNames;
      this.labels = new Map(this.model.muscles.map((m) => [m.name, m.label]));
      this.doc.body.dataset.model = '';
      this.loader.say('');
      if (this.beforeModel) {
        // gait2392's view again, as it was before the model opened.
        this.view.setCamera(this.beforeModel.view);
        this.state = { ...this.state, camera: this.beforeModel.link };
        this.beforeModel = null;
        this.writeUrl();
      }
      return;
    }
    const pending = this.pendingModel;
    this.pendingModel = null;
    // A link's model: the link holds its excitations and root mode (a dropped file is not in the link).
    const linked = this.state.model !== null;
    if (pending) {
      // A model opened: the camera frames its bodies (gait2392's is kept for its return), unless the link that
      // named it gave its camera. A restart of the model keeps the camera where the user left it.
      this.beforeModel ??= { view: this.view.cameraState(), link: this.state.camera };
      if (!(linked && this.linkCamera)) {
        this.view.frameNextLayout();
        // The link's camera was gait2392's: the model's is the framing until the user moves it.
        if (this.state.camera !== null) {
          this.state = { ...this.state, camera: null };
          this.writeUrl();
        }
      }
      this.linkCamera = false;
    }
    const known = new Set(info.muscles.map((m) => m.name));
    const initial =
      pending === null && before !== null
        ? before.excitations
        : linked
          ? Object.fromEntries(Object.entries(this.state.excitations).filter(([m]) => known.has(m)))
          : {};
    const actuators = new Set(info.actuators.map((a) => a.name));
    const initialControls =
      pending === null && before !== null
        ? before.controls
        : linked
          ? Object.fromEntries(Object.entries(this.state.controls).filter(([a]) => actuators.has(a)))
          : {};
    if (
      linked &&
      (Object.keys(initial).length !== Object.keys(this.state.excitations).length ||
        Object.keys(initialControls).length !== Object.keys(this.state.controls).length)
    ) {
      this.state = { ...this.state, excitations: initial, controls: initialControls };
      this.writeUrl();
    }
    const panel = new ModelPanel(
      this.el.panel,
      info,
      initial,
      {
        excitations: (values) => {
          this.client.send({ type: 'setExcitations', excitations: values });
          if (this.state.model !== null) {
            this.state = { ...this.state, excitations: { ...values } };
            this.writeUrl();
          }
        },
        controls: (values) => {
          this.client.send({ type: 'setControls', controls: values });
          if (this.state.model !== null) {
            this.state = { ...this.state, controls: { ...values } };
            this.writeUrl();
          }
        },
        select: (name) => this.select(this.names.indexOf(name)),
        pause: (paused) => {
          if (!paused && this.state.model !== null && this.state.steps !== null) {
            // Running on past the link's stop step: the link no longer describes the motion's end.
            this.state = { ...this.state, steps: null };
            this.writeUrl();
          }
          this.client.send({ type: 'pause', paused });
        },
        restart: () => this.restartModel(),
        pelvis: (mode) => {
          if (this.loaded) this.loaded.pelvis = mode;
          if (this.state.model !== null) {
            this.state = { ...this.state, pelvis: mode };
            this.writeUrl();
          }
          this.restartModel();
        },
        close: () => {
          this.client.send({ type: 'closeModel' });
          if (this.state.model !== null) {
            // gait2392 runs on as it was held: without excitations (a model link gave it none), its own pelvis.
            const pelvis = this.loaded?.ragdollPelvis ?? this.state.pelvis;
            this.state = { ...this.state, model: null, excitations: {}, controls: {}, pelvis };
            this.writeUrl();
          }
        },
      },
      initialControls,
    );
    this.panel.setHidden(true);
    this.loaded = {
      info,
      panel,
      readouts: null,
      asset: null,
      pelvis: info.pelvis ?? 'fixed',
      ragdollPelvis: before?.ragdollPelvis ?? this.state.pelvis,
    };
    this.names = info.muscles.map((m) => m.name);
    this.labels = new Map(info.muscles.map((m) => [m.name, m.label]));
    this.doc.body.dataset.model = info.name;
    const summary = modelSummary(info);
    this.loader.say([summary, ...info.warnings].join('. '));
    if (!pending) return;
    const loaded = this.loaded;
    modelBodies(pending.text, info, pending.meshes).then(
      (r) => {
        if (this.loaded !== loaded) return;
        loaded.asset = r.asset;
        this.view.setBones(r.asset);
        this.doc.body.dataset.modelMeshes = String(r.drawn.length);
        const meshes = [
          `meshes drawn: ${r.drawn.length}`,
          r.missing.length > 0 ? `${r.missing.length} not supplied (inertia ellipsoids instead)` : '',
          ...r.failed.slice(0, MESH_FAILURES_SAID),
          r.failed.length > MESH_FAILURES_SAID
            ? `${r.failed.length - MESH_FAILURES_SAID} more could not be read`
            : '',
        ].filter((t) => t !== '');
        this.loader.say([summary, ...info.warnings, meshes.join(', ')].join('. '));
      },
      (e: unknown) => {
        if (this.loaded === loaded)
          this.loader.say(`${summary}. The meshes could not be drawn: ${String(e)}`, 'error');
      },
    );
  }

  /** The loaded model again from t = 0 with its sliders' excitations and root mode (to a link's stop step). */
  private restartModel(): void {
    const loaded = this.loaded;
    if (!loaded) return;
    this.client.send({
      type: 'restart',
      run: {
        config: { ...this.config(), pelvis: loaded.pelvis, muscleModel: 'thelen' },
        excitations: loaded.panel.excitations(),
        stopAt: this.state.model !== null ? this.state.steps : null,
      },
    });
  }

  private select(muscle: number): void {
    this.selected = muscle;
    this.view.setSelected(muscle);
    const name = muscle >= 0 ? this.names[muscle]! : null;
    if (this.loaded) {
      // A loaded model's muscle: its plots over time (no curves: those are gait2392's parameters).
      this.loaded.panel.setSelected(name);
      const label = name ? this.labels.get(name) : undefined;
      this.plots.selectMuscle(
        name ? (label && label !== name ? `${label} · ${name}` : name) : null,
        null,
        this.loaded.info.muscles[muscle]?.optimalFiberLength ?? null,
      );
      return;
    }
    this.panel.setSelected(name);
    const m = name ? this.model.muscles[muscle]! : null;
    this.plots.selectMuscle(
      m ? `${m.label} · ${m.name}` : null,
      m
        ? muscleCurves(
            this.state.muscleModel,
            muscleParams(m, this.state.preset),
            (this.millardModel.muscles[muscle] as MillardMuscle | undefined) ?? null,
            this.deGrooteMuscles[muscle]!,
          )
        : null,
    );
  }

  private draw(now: number): void {
    const f = this.client.take();
    if (f && this.layout) {
      this.view.update(f.frame, Boolean(f.playback));
      if (this.frameMotion && f.playback) {
        // A motion starts where its file puts the pelvis (a walk is metres from the bench): frame the body there.
        this.frameMotion = false;
        this.view.resetView();
      }
      this.muscleValues.set(f.frame.muscles);
      const text = f.paused || now - this.lastText >= READOUT_TEXT_MS;
      if (text) this.lastText = now;
      const floor = this.layout.groundHeight;
      const com = floor === null ? Number.NaN : f.frame.balance[B_COM + 1]! - floor;
      this.readouts.update(this.layout.coordinates, f.frame.coordinates, f.time, f.step, text, com);
      this.panel.setPaused(f.paused);
      this.loaded?.readouts?.update(f.frame.coordinates, text);
      this.loaded?.panel.setPaused(f.paused);
      if (f.playback) this.timeline.update(f.playback, now);
      const m = this.selected;
      this.plots.push(
        // Along a motion the plots follow the motion's time.
        f.playback ? f.playback.time : f.time,
        f.frame.coordinates,
        m >= 0
          ? {
              activation: f.frame.muscles[MUSCLE_STRIDE * m + M_ACTIVATION]!,
              force: f.frame.muscles[MUSCLE_STRIDE * m + M_FORCE]!,
              fiberLength: f.frame.muscles[MUSCLE_STRIDE * m + M_FIBER_LENGTH]!,
            }
          : null,
      );
      this.lastStep = f.step;
      if (this.startPose === null) {
        // The first frame after a (re)build is the run's start (step 0).
        const q = f.frame.coordinates;
        this.startPose = Object.fromEntries(this.layout.coordinates.map((c, i) => [c, q[i]!]));
        this.showPose();
      }
      if (now - this.lastFollow >= FOLLOW_INTERVAL_MS) {
        // The controller's excitations on the muscle sliders, the body's pose on the free target sliders.
        if (this.state.targets !== null) this.panel.setExcitations(this.liveExcitations());
        this.panel.followCoordinates(this.layout.coordinates, f.frame.coordinates);
        this.lastFollow = now;
      }
      this.client.release(f.frame);
      this.showTooltip();
    }
    const drew = this.view.render();
    if (drew && f) {
      this.framesShown++;
      this.rate.frames++;
      this.readouts.frames(this.framesShown);
    }
    this.rateStep(now, this.lastStep);
    if (f && !this.firstFrameMarked) {
      // For the benchmark: navigation start to the first simulation frame on screen.
      performance.mark('musclepose:first-frame');
      this.firstFrameMarked = true;
      this.doc.body.dataset.firstFrame = 'true';
      this.loadBones();
    }
    if (now - this.lastPlot >= PLOT_INTERVAL_MS / 4) {
      this.plots.drawNext();
      this.lastPlot = now;
    }
  }

  /** gait2392's bones for a ragdoll layout: on subtalar feet, each talus a body of its own. */
  private ragdollBonesFor(layout: SimLayout): BoneAsset | null {
    const asset = this.ragdollBones;
    if (!asset || !onSubtalarFeet(layout.bodies)) return asset;
    this.subtalarBones ??= subtalarBones(asset, this.model);
    return this.subtalarBones;
  }

  /**
   * The bone meshes, fetched only once the first frame is on screen (the capsules stand in until they come).
   * body[data-bones] says how it went: loading, loaded or failed (the panel's note says why; capsules stay).
   */
  private loadBones(): void {
    const body = this.doc.body;
    body.dataset.bones = 'loading';
    loadBones(this.doc.baseURI, this.view.quality.software).then(
      (asset) => {
        this.ragdollBones = asset;
        if (!this.loaded) this.view.setBones(this.layout ? this.ragdollBonesFor(this.layout) : asset);
        body.dataset.bones = 'loaded';
      },
      (e: unknown) => {
        body.dataset.bones = 'failed';
        this.panel.setNote(
          `The bones could not load (${e instanceof Error ? e.message : String(e)}): capsules shown.`,
        );
      },
    );
  }

  /** fps (frames drawn with a new simulation frame) and steps/s over about a second of wall time. */
  private rateStep(now: number, step: number): void {
    const r = this.rate;
    if (step < 0) return;
    if (r.step < 0 || step < r.step) {
      this.rate = { wall: now, frames: 0, step };
      return;
    }
    const dt = (now - r.wall) / 1000;
    if (dt >= 1) {
      this.readouts.rates((step - r.step) / dt, r.frames / dt);
      this.rate = { wall: now, frames: 0, step };
    }
  }

  private showTooltip(): void {
    const t = this.el.tooltip;
    const m = this.hovered.muscle;
    if (m < 0 || !this.layout) {
      t.hidden = true;
      return;
    }
    const name = this.names[m]!;
    const force = this.muscleValues[MUSCLE_STRIDE * m + M_FORCE] ?? 0;
    t.textContent = `${this.labels.get(name) ?? name} (${name}): ${force.toFixed(0)} N`;
    t.style.left = `${this.hovered.x + 14}px`;
    t.style.top = `${this.hovered.y + 14}px`;
    t.hidden = false;
  }

  private showWarnings(warnings: readonly string[]): void {
    const box = this.el.warnings;
    const list = box.querySelector('ul');
    if (!list) return;
    list.replaceChildren();
    for (const w of warnings.slice(0, MAX_WARNINGS_SHOWN)) {
      const li = this.doc.createElement('li');
      li.textContent = w;
      list.append(li);
    }
    if (warnings.length > MAX_WARNINGS_SHOWN) {
      const li = this.doc.createElement('li');
      li.textContent = `… and ${warnings.length - MAX_WARNINGS_SHOWN} more`;
      list.append(li);
    }
    box.hidden = warnings.length === 0;
  }

  private showFailure(message: string, stack: string): void {
    const box = this.el.failure;
    const text = box.querySelector('[data-role="message"]');
    const detail = box.querySelector('pre');
    if (text) text.textContent = message;
    if (detail) detail.textContent = stack;
    box.hidden = false;
  }

  private writeUrl(): void {
    if (this.urlTimer !== null) return;
    this.urlTimer = setTimeout(() => {
      this.urlTimer = null;
      this.writeUrlNow();
    }, URL_THROTTLE_MS);
  }

  private writeUrlNow(): void {
    // Excitations in the running model's muscle order (a link's model's once it is open).
    const hash = encodeHash(
      this.state,
      this.state.model !== null && this.loaded ? this.names : this.ragdollNames,
    );
    if (this.doc.location.hash !== hash) this.doc.defaultView?.history.replaceState(null, '', hash);
  }

  private copyLink(): void {
    this.writeUrlNow();
    const href = this.doc.location.href;
    void navigator.clipboard?.writeText(href).then(
      () => this.panel.setNote('Link copied.', 'top'),
      () => this.panel.setNote(`Copy this link: ${href}`, 'top'),
    );
  }

  dispose(): void {
    cancelAnimationFrame(this.raf);
    if (this.urlTimer !== null) clearTimeout(this.urlTimer);
    for (const d of this.disposers) d();
    this.client.terminate();
    this.view.dispose();
    this.panel.dispose();
    this.drawer.dispose();
    this.plots.dispose();
    this.timeline.dispose();
    this.readouts.element.remove();
  }
}

/** Every file of a drop, folders walked (their paths kept), or the drop's files when it holds no folder. */
async function droppedFiles(
  transfer: DataTransfer,
  entries: readonly (FileSystemEntry | null)[],
): Promise<{ file: File; path: string }[]> {
  if (!entries.some((e) => e?.isDirectory))
    return [...transfer.files].map((f) => ({ file: f, path: f.name }));
  const out: { file: File; path: string }[] = [];
  const walk = async (entry: FileSystemEntry): Promise<void> => {
    if (entry.isFile) {
      const file = await new Promise<File>((resolve, reject) =>
        (entry as FileSystemFileEntry).file(resolve, reject),
      );
      out.push({ file, path: entry.fullPath });
      return;
    }
    const reader = (entry as FileSystemDirectoryEntry).createReader();
    // readEntries gives a batch at a time, an empty one at the end.
    for (;;) {
      const batch = await new Promise<FileSystemEntry[]>((resolve, reject) =>
        reader.readEntries(resolve, reject),
      );
      if (batch.length === 0) break;
      for (const e of batch) await walk(e);
    }
  };
  for (const e of entries) if (e) await walk(e);
  return out;
}
