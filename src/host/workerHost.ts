// What the simulation worker does, apart from being a worker: owns the Simulation, handles the page's messages
// one at a time (a rebuild finishes before the next message is read), steps against wall time on ticks, and
// sends frames whenever the page has a buffer set to spare. Each message is checked whole first
// (messageCheck.ts): a bad one is answered with a non-fatal error and changes nothing; only a failure of the
// simulation itself (a build or a step that throws) stops the worker. worker.ts binds it to the worker's
// global scope; tests drive it directly in Node.
import { DEFAULT_BALANCE, solverIterationsFor } from '../control/balance.ts';
import { PoseController } from '../control/index.ts';
import { mapMotion } from '../model/motion/mapping.ts';
import { MotionPlayer } from '../model/motion/player.ts';
import { MotionError, readMotion } from '../model/motion/read.ts';
import { musclesFor } from '../model/muscle/choice.ts';
import { MuscleSet } from '../model/muscle/muscleSet.ts';
import { ragdollColliders } from '../model/ragdoll/colliders.ts';
import type { AnyModel, Model } from '../model/schema.ts';
import { SimulationDiverged } from '../sim/modelSimulation.ts';
import type { Simulation, SimulationOptions } from '../sim/simulation.ts';
import { StepClock } from './clock.ts';
import { checkMessage, type Known, Rejection } from './messageCheck.ts';
import {
  type CreateModelSimulation,
  contactMeshesFrom,
  ModelRefusal,
  ModelRun,
  readModelText as readModel,
} from './modelMode.ts';
import {
  allocateFrame,
  B_COM,
  B_COP,
  B_SHARES,
  B_SOLES,
  type FrameBuffers,
  type FromWorker,
  fitsLayout,
  M_ACTIVATION,
  M_EXCITATION,
  M_FIBER_LENGTH,
  M_FORCE,
  M_POINT_COUNT,
  MAX_RECORDING_SAMPLES,
  type MotionInfo,
  MUSCLE_STRIDE,
  RECORDING_INTERVAL,
  type RunSpec,
  type SegmentShape,
  type SimLayout,
  type ToWorker,
  unhandled,
} from './protocol.ts';
import { Recorder } from './recorder.ts';

/** Most simulated time one tick may catch up (s): beyond it the simulation falls behind wall time. */
export const MAX_CATCH_UP = 0.1;
/** Buffer sets in circulation: one on screen, one in flight, one being filled. */
export const FRAME_POOL = 3;
/**
 * Shortest wall time between two frames while running (s): a display shows ~60 a second, more would only
 * cost messages. Paused frames (after a step, a stop or an excitation change) go out at once.
 */
export const MIN_FRAME_INTERVAL = 0.012;
export { MAX_STEP_COUNT, SPEED_RANGE } from './messageCheck.ts';

export interface HostEnv {
  post(message: FromWorker): void;
  /** Wall time, s (monotonic). Decides how many steps run, never what they compute. */
  now(): number;
  createSimulation(model: Model, options: SimulationOptions): Promise<Simulation>;
  /** Builds a loaded model's simulation (absent: `openModel` is refused). */
  createModelSimulation?: CreateModelSimulation;
}

/** What a loaded model does not take (the ragdoll's controller, pushes, recording and motions). */
const NOT_WITH_A_MODEL: ReadonlySet<string> = new Set([
  'setTargets',
  'poseControl',
  'push',
  'recording',
  'motion',
  'playback',
  'closeMotion',
]);

export class SimHost {
  private model: Model | null = null;
  /** init's Millard model (null: none came; messageCheck then refuses runs that need it). */
  private millardModel: AnyModel | null = null;
  /** The names messages may use (the model's muscles, the pose coordinates); null until init. */
  private known: Known | null = null;
  private sim: Simulation | null = null;
  /** The pose controller while pose control is on (run.targets not null, pelvis fixed), else null. */
  private controller: PoseController | null = null;
  private layout: SimLayout | null = null;
  private clock: StepClock | null = null;
  private run: RunSpec | null = null;
  private paused = false;
  private speed = 1;
  private free: FrameBuffers[] = [];
  /** The state changed since the last frame sent. */
  private dirty = false;
  /** The next frame answers a page message and goes out at once (playback). */
  private urgent = false;
  private lastSent = Number.NEGATIVE_INFINITY;
  /** The next of the run's pushes to apply (they are in step order). */
  private nextPush = 0;
  /** The problem the page was last told of. */
  private problem: string | null = null;
  private readonly com = new Float64Array(6);
  /** The run so far, sampled every `recordEvery` steps from t = 0 (a `recording` request sends it). */
  private recorder: Recorder | null = null;
  private recordEvery = 1;
  private failed = false;
  private queue: Promise<void> = Promise.resolve();
  private busy = 0;
  /**
   * The open motion (null: none): its player, built for the run's muscles, and the playback state. While one
   * is open the simulation is held (not stepped) and the frames show the motion.
   */
  private playback: {
    player: MotionPlayer;
    name: string;
    playing: boolean;
    speed: number;
    loop: boolean;
    /** Wall time of the last advance (s), null after a pause or a rebuild. */
    wall: number | null;
  } | null = null;
  private scratch: {
    activations: Float32Array<ArrayBuffer>;
    forces: Float32Array<ArrayBuffer>;
    fibers: Float32Array<ArrayBuffer>;
  } | null = null;

  /**
   * The open model (null: none, the ragdoll runs): while there is one the ragdoll is held (not stepped) and the
   * frames, steps and excitations are the model's. `known` is then the model's names, `ragdollKnown` init's.
   */
  private modelRun: ModelRun | null = null;
  private modelClock: StepClock | null = null;
  private modelStopAt: number | null = null;
  private ragdollKnown: Known | null = null;

  constructor(private readonly env: HostEnv) {}

  /**
   * Queues a page message (anything: it is checked when its turn comes, against the state the messages
   * before it left); messages are handled in order, each after the previous one (rebuilds included).
   */
  receive(message: unknown): Promise<void> {
    this.busy++;
    this.queue = this.queue
      .then(() => (this.failed ? undefined : this.accept(message)))
      .catch((e: unknown) => this.fail(e))
      .finally(() => {
        this.busy--;
      });
    return this.queue;
  }

  /** A page message that could not even be read (the worker's `messageerror`): refused like a bad one. */
  unreadable(): void {
    if (this.failed) return;
    this.reject(
      new Rejection(null, '', 'a page message could not be read (it did not survive structured cloning)'),
    );
  }

  /** Digest of the simulation's whole state (Simulation.stateHash), null before init: for determinism checks. */
  stateHash(): string | null {
    return this.sim?.stateHash() ?? null;
  }

  private accept(raw: unknown): Promise<void> | undefined {
    let checked: ReturnType<typeof checkMessage>;
    try {
      checked = checkMessage(raw, this.known);
    } catch (e) {
      if (!(e instanceof Rejection)) throw e;
      this.reject(e);
      return undefined;
    }
    return this.handle(checked.message, checked.known);
  }

  private reject(r: Rejection): void {
    this.env.post({ type: 'error', fatal: false, message: r.message, request: r.request, field: r.field });
  }

  /** Runs the steps due now and sends a frame if one is wanted and a buffer set is free. */
  tick(): void {
    if (this.failed || this.busy > 0 || !this.sim || !this.clock || !this.run) return;
    try {
      if (this.modelRun) {
        this.tickModel(this.modelRun);
        this.flush();
        return;
      }
      if (this.playback) {
        this.advancePlayback();
        this.flush();
        return;
      }
      const due = this.clock.due(this.env.now(), this.speed);
      if (!this.paused) {
        const stopAt = this.run.stopAt;
        const n = stopAt === null ? due : Math.min(due, Math.max(0, stopAt - this.sim.steps));
        if (n > 0) {
          this.advance(n);
          this.dirty = true;
        }
        if (stopAt !== null && this.sim.steps >= stopAt) this.setPaused(true);
      }
      this.flush();
    } catch (e) {
      this.fail(e);
    }
  }

  get running(): boolean {
    return this.sim !== null && !this.paused && !this.failed;
  }

  /** A checked message (messageCheck.ts); `known` is what an init's model brings. */
  private async handle(message: ToWorker, known: Known | null): Promise<void> {
    if (this.modelRun) {
      if (NOT_WITH_A_MODEL.has(message.type)) {
        this.reject(
          new Rejection(message.type, '', 'not available while a loaded model runs (close the model first)'),
        );
        return;
      }
      if (await this.handleModel(message)) return;
    }
    switch (message.type) {
      case 'init':
        this.model = message.model;
        this.millardModel = message.millardModel ?? null;
        this.known = known;
        this.speed = message.speed;
        this.paused = message.paused;
        await this.rebuild(message.run);
        return;
      case 'restart':
        // A run with a stop step replays to it from t = 0, paused or not before (a link's `steps=`).
        if (message.run.stopAt !== null) this.setPaused(message.run.stopAt <= 0);
        await this.rebuild(message.run);
        return;
      case 'setExcitations': {
        const sim = this.need();
        sim.setExcitations(message.excitations, 0);
        // A motion's muscles without the file's activations take the excitations: show them at once.
        if (this.playback) {
          this.playback.player.seek(this.playback.player.time, sim.excitations);
          this.showNow();
          return;
        }
        this.dirty = true;
        this.flush();
        return;
      }
      case 'setTargets': {
        const run = this.needRun();
        this.run = { ...run, targets: { ...(run.targets ?? {}), ...message.targets } };
        this.controller?.setTargets(message.targets);
        this.updateController();
        return;
      }
      case 'poseControl': {
        const run = this.needRun();
        if (message.enabled !== (run.targets != null)) {
          this.run = { ...run, targets: message.enabled ? {} : null };
        }
        this.updateController();
        return;
      }
      case 'pause':
        // Running on past the stop step: it no longer stops (the model's, when one is open, or the ragdoll's).
        if (!message.paused && this.run) this.run = { ...this.run, stopAt: null };
        if (!message.paused) this.modelStopAt = null;
        this.setPaused(message.paused);
        this.flush();
        return;
      case 'step': {
        this.need();
        this.setPaused(true);
        this.advance(message.count);
        this.dirty = true;
        this.flush();
        return;
      }
      case 'speed':
        this.speed = message.speed;
        return;
      case 'push': {
        const sim = this.need();
        const run = this.needRun();
        if (message.body === 'pelvis' && run.config.pelvis === 'fixed') {
          this.reject(new Rejection('push', 'body', 'the pelvis is fixed: only a free pelvis can be pushed'));
          return;
        }
        if (!sim.bodyNames.includes(message.body)) {
          const feet = run.config.feet;
          this.reject(
            new Rejection('push', 'body', `${message.body} is not a body of the ragdoll on ${feet} feet`),
          );
          return;
        }
        const push = {
          step: sim.steps,
          body: message.body,
          force: message.force,
          duration: message.duration,
        };
        this.run = { ...run, pushes: [...(run.pushes ?? []), push] };
        this.nextPush = this.run.pushes!.length;
        sim.push(push.body, push.force, push.duration);
        this.env.post({ type: 'pushed', push });
        return;
      }
      case 'recording': {
        const sim = this.need();
        const recording = {
          ...this.recorder!.snapshot(sim),
          config: this.needRun().config,
          interval: this.recordEvery * sim.dt,
        };
        this.env.post({ type: 'recording', id: message.id, recording });
        return;
      }
      case 'motion':
        this.openMotion(message.text, message.name);
        return;
      case 'playback':
        this.controlPlayback(message);
        return;
      case 'openModel':
        await this.openModel(message);
        return;
      case 'closeModel':
        this.reject(new Rejection('closeModel', '', 'no model is open'));
        return;
      case 'setControls':
        // messageCheck refuses every name while gait2392 runs (it has no CoordinateActuator).
        return;
      case 'closeMotion':
        this.need();
        this.playback = null;
        // The simulation was held, not paused: the time the motion played is not owed.
        this.clock?.hold();
        this.showNow();
        return;
      case 'release':
        // A set that no longer fits (a rebuild changed the layout) is dropped; so is one already in the pool.
        if (
          this.layout &&
          fitsLayout(message.frame, this.layout) &&
          this.free.length < FRAME_POOL &&
          !this.free.includes(message.frame)
        ) {
          this.free.push(message.frame);
        }
        this.flush();
        return;
      default:
        unhandled(message);
    }
  }

  private needRun(): RunSpec {
    if (!this.run) throw new Error('the simulation is not built yet (no init message)');
    return this.run;
  }

  /** Whether the run asks for pose control: targets given (on the bench, or standing with the pelvis free). */
  private static wantsControl(run: RunSpec): boolean {
    return run.targets != null;
  }

  /**
   * Makes the controller match the run: created (with the run's targets) when pose control is asked for and
   * there is none, dropped when it is not. A new controller starts from the body's current pose.
   */
  private updateController(): void {
    const run = this.run;
    const sim = this.sim;
    if (!run || !sim || !this.model || !SimHost.wantsControl(run)) {
      this.controller = null;
      return;
    }
    if (this.controller) return;
    // The controller takes masses, gravity and muscle parameters from the simulation it drives.
    const controller = new PoseController(this.model, sim, {
      balance: run.config.balance ?? DEFAULT_BALANCE,
    });
    controller.setTargets(run.targets ?? {});
    this.controller = controller;
  }

  /**
   * n physics steps, through the pose controller when it is on (it sets the excitations before them), each of
   * the run's pushes starting before its step, the recording sampled after every recordEvery-th step.
   */
  private advance(n: number): void {
    const sim = this.sim;
    if (!sim) return;
    const pushes = this.run?.pushes ?? [];
    let left = n;
    while (left > 0) {
      while (this.nextPush < pushes.length && pushes[this.nextPush]!.step < sim.steps) this.nextPush++;
      const next = pushes[this.nextPush];
      if (next && next.step === sim.steps) {
        sim.push(next.body, next.force, next.duration);
        this.nextPush++;
        continue;
      }
      const toSample = this.recordEvery - (sim.steps % this.recordEvery);
      const run = Math.min(next ? Math.min(left, next.step - sim.steps) : left, toSample);
      if (this.controller) this.controller.step(run);
      else sim.step(run);
      left -= run;
      if (sim.steps % this.recordEvery === 0) this.recorder?.sample(sim);
    }
    this.notice();
  }

  /** Tells the page when the controller's stance starts or stops reporting a problem. */
  private notice(): void {
    const problem = this.controller?.stance?.problem ?? null;
    if (problem === this.problem) return;
    this.problem = problem;
    this.env.post({ type: 'notice', message: problem });
  }

  /** Whether the pose controller drives the excitations now. */
  get poseControlled(): boolean {
    return this.controller !== null;
  }

  private need(): Simulation {
    if (!this.sim) throw new Error('the simulation is not built yet (no init message)');
    return this.sim;
  }

  private setPaused(paused: boolean): void {
    if (paused !== this.paused) this.dirty = true;
    this.paused = paused;
    // Time spent paused is not owed when running again.
    this.clock?.hold();
    this.modelClock?.hold();
  }

  private async rebuild(run: RunSpec): Promise<void> {
    const model = this.model;
    if (!model) throw new Error('restart before init');
    this.sim?.free();
    this.sim = null;
    this.controller = null;
    const sim = await this.env.createSimulation(model, {
      preset: run.config.preset,
      pelvis: run.config.pelvis,
      activationDynamics: run.config.activationDynamics,
      excitations: run.excitations,
      muscles: musclesFor(run.config.muscleModel, model, this.millardModel),
      subtalar: run.config.feet === 'subtalar',
      stride: run.config.stride ?? 0,
      solverIterations:
        run.config.pelvis === 'free'
          ? solverIterationsFor(run.config.balance ?? DEFAULT_BALANCE, run.config.feet === 'subtalar')
          : undefined,
    });
    this.sim = sim;
    this.run = run;
    this.nextPush = 0;
    this.recordEvery = Math.max(1, Math.round(RECORDING_INTERVAL / sim.dt));
    this.recorder = new Recorder(sim, MAX_RECORDING_SAMPLES);
    this.recorder.sample(sim);
    this.problem = null;
    this.updateController();
    const previous = this.layout;
    this.layout = layoutOf(sim, run);
    if (!previous || !sameSizes(previous, this.layout)) {
      this.free = Array.from({ length: FRAME_POOL }, () => allocateFrame(this.layout!));
    }
    const n = sim.muscleNames.length;
    this.scratch = {
      activations: new Float32Array(n),
      forces: new Float32Array(n),
      fibers: new Float32Array(n),
    };
    this.clock = new StepClock(sim.dt, Math.max(sim.dt, MAX_CATCH_UP));
    if (run.stopAt !== null && run.stopAt <= 0) this.paused = true;
    if (this.playback) {
      // The open motion plays on, its muscles now the new run's, mapped onto this ragdoll's coordinates (other
      // feet have other ones: the subtalars played or lacking); the page hears when what is played changed.
      const old = this.playback.player;
      const mapping = mapMotion(old.motion, model, sim.spec);
      const player = new MotionPlayer(model, sim.spec, old.motion, mapping, this.motionMuscles(sim, run));
      player.seek(old.time, sim.excitations);
      this.playback = { ...this.playback, player, wall: this.env.now() };
      if (mapping.lacking.join() !== old.mapping.lacking.join()) {
        this.env.post({ type: 'motion', motion: motionInfo(player, this.playback.name) });
      }
      this.urgent = true;
    }
    this.env.post({ type: 'ready', layout: this.layout });
    this.dirty = true;
    this.flush();
  }

  /** A frame for what the page just asked of the playback, without waiting out the running frame interval. */
  private showNow(): void {
    this.urgent = true;
    this.dirty = true;
    this.flush();
  }

  private flush(): void {
    if (!this.dirty || !this.sim || this.free.length === 0) return;
    if (this.modelRun) {
      this.flushModel(this.modelRun);
      return;
    }
    const now = this.env.now();
    if (!this.paused && !this.urgent && now - this.lastSent < MIN_FRAME_INTERVAL) return;
    this.urgent = false;
    this.lastSent = now;
    const frame = this.free.pop()!;
    const playback = this.playback;
    if (playback) this.fillPlayback(this.sim, playback.player, frame);
    else this.fill(this.sim, frame);
    this.dirty = false;
    this.env.post({
      type: 'frame',
      step: this.sim.steps,
      time: this.sim.time,
      paused: this.paused,
      frame,
      playback: playback ? { time: playback.player.time, playing: playback.playing } : null,
    });
  }

  private fill(sim: Simulation, frame: FrameBuffers): void {
    const s = this.scratch!;
    sim.bodyTransforms(frame.bodies);
    sim.coordinates(frame.coordinates);
    sim.activations(s.activations);
    sim.forces(s.forces);
    sim.fiberLengths(s.fibers);
    const paths = sim.pathPoints(frame.points);
    const excitations = sim.excitations;
    const m = frame.muscles;
    for (let i = 0; i < s.activations.length; i++) {
      const o = MUSCLE_STRIDE * i;
      m[o + M_EXCITATION] = excitations[i]!;
      m[o + M_ACTIVATION] = s.activations[i]!;
      m[o + M_FORCE] = s.forces[i]!;
      m[o + M_FIBER_LENGTH] = s.fibers[i]!;
      m[o + M_POINT_COUNT] = paths.count[i]!;
    }
    this.fillBalance(sim, frame.balance);
  }

  /** The COM, and with a standing controller the centre of pressure it asks for and its soles and shares. */
  private fillBalance(sim: Simulation, b: Float32Array): void {
    const stance = this.controller?.stance ?? null;
    b.fill(0);
    const com = stance ? stance.com : sim.centreOfMass(this.com);
    for (let i = 0; i < 3; i++) b[B_COM + i] = com[i]!;
    if (!stance) {
      b.fill(Number.NaN, B_COP, B_COP + 3);
      return;
    }
    b.set(stance.centreOfPressure, B_COP);
    b.set(stance.soles, B_SOLES);
    b.set(stance.shares, B_SHARES);
  }

  /** The muscles a motion is equilibrated with: the run's class and properties, under its preset and rules. */
  private motionMuscles(sim: Simulation, run: RunSpec): MuscleSet {
    return new MuscleSet(this.model!, {
      preset: run.config.preset,
      rules: sim.rules,
      activationDynamics: run.config.activationDynamics,
      substeps: 1,
      fiberInterval: 1,
      muscles: musclesFor(run.config.muscleModel, this.model!, this.millardModel),
    });
  }

  /** Reads and opens a motion, playing from its start; a file that cannot be read is refused, nothing changed. */
  private openMotion(text: string, name: string): void {
    const sim = this.need();
    const run = this.needRun();
    let player: MotionPlayer;
    try {
      const motion = readMotion(text, { fileName: name });
      const mapping = mapMotion(motion, this.model!, sim.spec);
      player = new MotionPlayer(this.model!, sim.spec, motion, mapping, this.motionMuscles(sim, run));
    } catch (e) {
      if (!(e instanceof MotionError)) throw e;
      this.reject(new Rejection('motion', 'text', `${name === '' ? 'the file' : name}: ${e.message}`));
      return;
    }
    player.seek(player.start, sim.excitations);
    const keep = this.playback;
    this.playback = {
      player,
      name,
      playing: true,
      speed: keep?.speed ?? 1,
      loop: keep?.loop ?? true,
      wall: this.env.now(),
    };
    this.env.post({ type: 'motion', motion: motionInfo(player, name) });
    this.showNow();
  }

  private controlPlayback(message: Extract<ToWorker, { type: 'playback' }>): void {
    this.need();
    const p = this.playback;
    if (!p) {
      this.reject(new Rejection('playback', '', 'no motion is open (send motion first)'));
      return;
    }
    if (message.speed !== undefined) p.speed = message.speed;
    if (message.loop !== undefined) p.loop = message.loop;
    if (message.time !== undefined) p.player.seek(message.time, this.sim!.excitations);
    if (message.playing !== undefined) {
      // Play at the end (not looping) starts again from the start, as a player's play button does.
      if (message.playing && !p.playing && message.time === undefined && p.player.time >= p.player.end) {
        p.player.seek(p.player.start, this.sim!.excitations);
      }
      if (message.playing && !p.playing) p.wall = this.env.now();
      p.playing = message.playing;
    }
    this.showNow();
  }

  /** Moves the playing motion on by the wall time since the last tick times its speed (looping or stopping). */
  private advancePlayback(): void {
    const p = this.playback!;
    const now = this.env.now();
    if (!p.playing) {
      p.wall = null;
      return;
    }
    if (p.wall === null || now < p.wall) {
      p.wall = now;
      return;
    }
    // Like the simulation's catch-up limit: a long stall does not jump the motion ahead.
    const dt = Math.min(now - p.wall, MAX_CATCH_UP) * p.speed;
    p.wall = now;
    if (dt <= 0) return;
    const player = p.player;
    let t = player.time + dt;
    if (t >= player.end) {
      const span = player.end - player.start;
      if (p.loop && span > 0) t = player.start + ((t - player.start) % span);
      else {
        t = player.end;
        p.playing = false;
      }
    }
    player.seek(t, this.sim!.excitations);
    this.dirty = true;
  }

  /** A frame of the motion: the posed bodies, their muscles at equilibrium and the coordinates read back. */
  private fillPlayback(sim: Simulation, player: MotionPlayer, frame: FrameBuffers): void {
    frame.bodies.set(player.poses);
    frame.coordinates.set(player.coordinates);
    const paths = player.geometry.paths;
    frame.points.set(paths.points);
    const muscles = player.muscles;
    const excitations = sim.excitations;
    const m = frame.muscles;
    for (let i = 0; i < muscles.names.length; i++) {
      const o = MUSCLE_STRIDE * i;
      m[o + M_EXCITATION] = excitations[i]!;
      m[o + M_ACTIVATION] = muscles.activations[i]!;
      m[o + M_FORCE] = muscles.tensions[i]!;
      m[o + M_FIBER_LENGTH] = muscles.fiberLengths[i]!;
      m[o + M_POINT_COUNT] = paths.count[i]!;
    }
    const b = frame.balance;
    b.fill(0);
    player.centreOfMass(this.com);
    for (let i = 0; i < 3; i++) b[B_COM + i] = this.com[i]!;
    b.fill(Number.NaN, B_COP, B_COP + 3);
  }

  /** The messages a loaded model takes itself; returns false for those handled as without one (release, init). */
  private async handleModel(message: ToWorker): Promise<boolean> {
    const model = this.modelRun!;
    switch (message.type) {
      case 'setExcitations':
        model.setExcitations(message.excitations);
        this.dirty = true;
        this.flush();
        return true;
      case 'setControls':
        model.setControls(message.controls);
        return true;
      case 'restart': {
        const run = message.run;
        if (run.targets != null || (run.pushes?.length ?? 0) > 0) {
          this.reject(new Rejection('restart', 'run', 'a loaded model takes no targets or pushes'));
          return true;
        }
        await this.buildModel(
          model.model,
          model.name,
          run.config.pelvis,
          run.excitations,
          model.controlRecord(),
          run.stopAt,
          model.contactMeshes,
        );
        return true;
      }
      case 'step':
        this.setPaused(true);
        this.stepModel(model, message.count);
        this.flush();
        return true;
      case 'openModel':
        await this.openModel(message);
        return true;
      case 'closeModel': {
        model.free();
        this.modelRun = null;
        this.modelClock = null;
        this.known = this.ragdollKnown;
        this.env.post({ type: 'model', model: null });
        // The ragdoll was held, not paused: the time the model ran is not owed.
        this.clock?.hold();
        this.showLayout(layoutOf(this.sim!, this.run!));
        return true;
      }
      default:
        return false;
    }
  }

  /** Reads and opens a model; one it cannot read or simulate is refused and what ran runs on. */
  private async openModel(message: Extract<ToWorker, { type: 'openModel' }>): Promise<void> {
    this.need();
    const create = this.env.createModelSimulation;
    if (!create) {
      this.reject(new Rejection('openModel', '', 'this worker cannot simulate loaded models'));
      return;
    }
    let any: ReturnType<typeof readModel>;
    try {
      any = readModel(message.text, message.name);
    } catch (e) {
      if (!(e instanceof ModelRefusal)) throw e;
      this.reject(new Rejection('openModel', 'text', e.message));
      return;
    }
    let meshes: ReturnType<typeof contactMeshesFrom>;
    try {
      meshes = contactMeshesFrom(any, message.contactMeshes ?? {}, message.name);
    } catch (e) {
      if (!(e instanceof ModelRefusal)) throw e;
      this.reject(new Rejection('openModel', 'contactMeshes', e.message));
      return;
    }
    await this.buildModel(
      any,
      message.name,
      message.pelvis,
      message.excitations,
      message.controls,
      message.stopAt,
      meshes,
    );
  }

  /** Builds a model's run from t = 0 and makes it the one that runs (the previous one kept if this fails). */
  private async buildModel(
    any: Parameters<typeof ModelRun.build>[0],
    name: string,
    pelvis: Parameters<typeof ModelRun.build>[2],
    excitations: Readonly<Record<string, number>>,
    /** Its CoordinateActuators' controls (a link's `u=`), from t = 0 with the excitations, as `--activations`. */
    controls: Readonly<Record<string, number>>,
    stopAt: number | null,
    contactMeshes: Parameters<typeof ModelRun.build>[5],
  ): Promise<void> {
    let model: ModelRun;
    try {
      model = await ModelRun.build(
        any,
        name,
        pelvis,
        { ...excitations, ...controls },
        this.env.createModelSimulation!,
        contactMeshes,
      );
    } catch (e) {
      if (!(e instanceof ModelRefusal)) throw e;
      this.reject(new Rejection('openModel', 'text', e.message));
      return;
    }
    const unknown = Object.keys(excitations).filter(
      (m) => !model.sim.muscleNames.includes(m) && !model.sim.actuatorNames.includes(m),
    );
    // A control names an actuator (a CoordinateActuator or a body actuator): one the model lacks is said as such, not as a muscle.
    const unknownControls = Object.keys(controls).filter((a) => !model.sim.actuatorNames.includes(a));
    const warnings = [
      ...model.info.warnings,
      ...(unknown.length === 0
        ? []
        : [`excitations of muscles the model lacks were dropped: ${unknown.join(', ')}`]),
      ...(unknownControls.length === 0
        ? []
        : [`controls of actuators the model lacks were dropped: ${unknownControls.join(', ')}`]),
    ];
    this.modelRun?.free();
    if (!this.modelRun) this.ragdollKnown = this.known;
    this.modelRun = model;
    this.modelStopAt = stopAt;
    // A run with a stop step replays to it from t = 0, paused or not before (a link's `steps=`), as the ragdoll's.
    if (stopAt !== null) this.setPaused(stopAt <= 0);
    this.modelClock = new StepClock(model.sim.dt, Math.max(model.sim.dt, MAX_CATCH_UP));
    this.known = {
      muscles: new Set(model.sim.muscleNames),
      millard: false,
      coordinates: new Map(),
      bodies: [],
      actuators: new Set(model.sim.actuatorNames),
    };
    this.env.post({ type: 'model', model: { ...model.info, warnings } });
    this.showLayout(model.layout);
  }

  /** Sends a (new) layout with buffers that fit it, then a frame. */
  private showLayout(layout: SimLayout): void {
    const previous = this.layout;
    this.layout = layout;
    if (!previous || !sameSizes(previous, layout)) {
      this.free = Array.from({ length: FRAME_POOL }, () => allocateFrame(layout));
    }
    this.env.post({ type: 'ready', layout });
    this.urgent = true;
    this.dirty = true;
    this.flush();
  }

  /** The model's steps due now (against its own clock, to its stop step). */
  private tickModel(model: ModelRun): void {
    const due = this.modelClock!.due(this.env.now(), this.speed);
    if (this.paused) return;
    const stopAt = this.modelStopAt;
    const n = stopAt === null ? due : Math.min(due, Math.max(0, stopAt - model.sim.steps));
    if (n > 0) this.stepModel(model, n);
    if (stopAt !== null && model.sim.steps >= stopAt) this.setPaused(true);
  }

  /**
   * n steps of the open model. One that diverges (SimulationDiverged) pauses it where it was and says why; the
   * model stays open (closing it goes back to the ragdoll), and a step asked of it again says so again.
   */
  private stepModel(model: ModelRun, n: number): void {
    try {
      model.sim.step(n);
    } catch (e) {
      if (!(e instanceof SimulationDiverged)) throw e;
      this.setPaused(true);
      this.env.post({ type: 'diverged', message: e.message });
    }
    this.dirty = true;
  }

  private flushModel(model: ModelRun): void {
    const now = this.env.now();
    if (!this.paused && !this.urgent && now - this.lastSent < MIN_FRAME_INTERVAL) return;
    this.urgent = false;
    this.lastSent = now;
    const frame = this.free.pop()!;
    model.fill(frame);
    this.dirty = false;
    this.env.post({
      type: 'frame',
      step: model.sim.steps,
      time: model.sim.time,
      paused: this.paused,
      frame,
      playback: null,
    });
  }

  /** The open model's name (null: the ragdoll runs). */
  get openModelName(): string | null {
    return this.modelRun?.name ?? null;
  }

  /** Whether a motion is open (the frames show it, the simulation is held). */
  get playingMotion(): boolean {
    return this.playback !== null;
  }

  private fail(e: unknown): void {
    this.failed = true;
    const error = e instanceof Error ? e : new Error(String(e));
    this.env.post({ type: 'error', fatal: true, message: error.message, stack: error.stack ?? '' });
  }
}

function sameSizes(a: SimLayout, b: SimLayout): boolean {
  return fitsLayout(allocateFrame(a), b);
}

const tuple = (v: { x: number; y: number; z: number }): [number, number, number] => [v.x, v.y, v.z];

/** The layout of a simulation's frames, with the ragdoll's contact shapes as the bodies' visuals. */
export function layoutOf(sim: Simulation, run: RunSpec): SimLayout {
  const shapes: SegmentShape[][] = sim.bodyNames.map(() => []);
  for (const c of ragdollColliders(sim.spec)) {
    for (const s of c.shapes) {
      shapes[c.body]!.push(
        s.kind === 'capsule'
          ? { kind: 'capsule', from: tuple(s.from), to: tuple(s.to), radius: s.radius }
          : s.kind === 'box'
            ? { kind: 'box', center: tuple(s.center), halfExtents: tuple(s.halfExtents) }
            : { kind: 'ball', center: tuple(s.center), radius: s.radius },
      );
    }
  }
  const paths = sim.pathPoints();
  const ground = sim.groundHeight;
  return {
    dt: sim.dt,
    config: run.config,
    bodies: sim.bodyNames.map((name, i) => ({ name, shapes: shapes[i]! })),
    muscles: sim.muscleNames,
    pointFirst: Array.from(paths.first),
    pointCapacity: capacities(paths.first, paths.points.length / 3),
    coordinates: sim.coordinateNames,
    groundHeight: Number.isNaN(ground) ? null : ground,
  };
}

/** Slots per muscle from the first-slot table (slots are contiguous in muscle order). */
function capacities(first: Int32Array, slots: number): number[] {
  return Array.from(first, (f, m) => (m + 1 < first.length ? first[m + 1]! : slots) - f);
}

/** How many unused column labels a MotionInfo lists. */
const UNUSED_SAMPLE = 8;

function motionInfo(player: MotionPlayer, name: string): MotionInfo {
  const { motion, mapping } = player;
  return {
    name,
    start: player.start,
    end: player.end,
    rows: motion.time.length,
    inDegrees: motion.inDegrees,
    degreesFrom: motion.degreesFrom,
    played: mapping.played,
    lacking: mapping.lacking,
    missing: mapping.missing,
    unused: mapping.unused.length,
    unusedSample: mapping.unused.slice(0, UNUSED_SAMPLE),
    activations: mapping.hasActivations ? 'file' : 'excitations',
    warnings: [...motion.warnings, ...mapping.warnings],
  };
}
