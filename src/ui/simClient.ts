// The page's end of the worker: starts the module worker, posts typed messages, and hands frames to the app
// keeping at most one unrendered frame (an older one goes straight back to the worker for reuse). A fatal error
// ends the client; a refused message (the worker runs on, unchanged) is only shown.
import {
  type FrameBuffers,
  type FromWorker,
  type ModelInfo,
  type MotionInfo,
  type Push,
  postToWorker,
  type Recording,
  type SimLayout,
  type ToWorker,
  unhandled,
} from '../host/protocol.ts';

/** Simulated seconds per wall second at start. */
export const DEFAULT_SPEED = 1;

export interface FrameInfo {
  readonly step: number;
  readonly time: number;
  readonly paused: boolean;
  readonly frame: FrameBuffers;
  /** While a motion is open: the time of the file it shows (s) and whether it plays. */
  readonly playback: { readonly time: number; readonly playing: boolean } | null;
}

export interface ClientEvents {
  ready(layout: SimLayout): void;
  /** The worker failed (a thrown error, or the worker script itself). */
  error(message: string, stack: string): void;
  /**
   * The worker refused one message (a bug of the page's: a field it checks was wrong) and runs on, its state
   * as it was. Without this listener the refusal goes to error() with an empty stack, the client alive.
   */
  rejected?(message: string): void;
  /** A push the page asked for was applied, from this step on (a link can hold it). */
  pushed?(push: Push): void;
  /** The controller cannot do what its targets ask (its reason), or can again (null). */
  notice?(message: string | null): void;
  /** A motion was opened and plays. */
  motion?(motion: MotionInfo): void;
  /** A motion or playback message was refused (a file the worker cannot read): its reason. */
  motionRefused?(message: string): void;
  /** A model was opened (its layout follows), or closed (null: the ragdoll again). */
  model?(model: ModelInfo | null): void;
  /** An openModel was refused (a model the worker cannot read or simulate): its reason; what ran runs on. */
  modelRefused?(message: string): void;
  /** The open model's simulation diverged: the worker paused it where it was; the reason (when, which body). */
  diverged?(message: string): void;
}

/** Refusals kept while nobody listens yet (a page that sends junk in a loop would otherwise pile them up). */
const MAX_EARLY_REJECTIONS = 10;

export class SimClient {
  private readonly worker: Worker;
  private pending: FrameInfo | null = null;
  private dead = false;
  private events: ClientEvents | null = null;
  /** What arrived before anyone listened (the app's code still loading): the latest layout, refusals, a failure. */
  private earlyLayout: SimLayout | null = null;
  private early: { message: string; stack: string } | null = null;
  private earlyRejections: string[] = [];
  /** Recording requests waiting for their answer, by id. */
  private readonly recordings = new Map<number, (recording: Recording) => void>();
  private nextRecording = 0;

  /** Starts the worker at once (it loads while the page fetches the model); listen() before init. */
  constructor() {
    this.worker = new Worker(new URL('../host/worker.ts', import.meta.url), { type: 'module' });
    this.worker.addEventListener('message', this.onMessage);
    this.worker.addEventListener('error', this.onError);
    this.worker.addEventListener('messageerror', this.onMessageError);
  }

  listen(events: ClientEvents): void {
    this.events = events;
    if (this.earlyLayout) events.ready(this.earlyLayout);
    this.earlyLayout = null;
    for (const message of this.earlyRejections) showRefusal(events, message);
    this.earlyRejections = [];
    if (this.early) events.error(this.early.message, this.early.stack);
  }

  private refused(message: string): void {
    // Also in the console: a refusal is a page bug, and the console keeps every one with its time.
    console.warn(`simulation worker refused a message: ${message}`);
    if (this.events) showRefusal(this.events, message);
    else if (this.earlyRejections.length < MAX_EARLY_REJECTIONS) this.earlyRejections.push(message);
  }

  private failed(message: string, stack: string): void {
    this.dead = true;
    if (this.events) this.events.error(message, stack);
    else this.early = { message, stack };
  }

  send(message: ToWorker): void {
    if (!this.dead) postToWorker(this.worker, message);
  }

  /** The newest frame not yet taken, or null. The caller gives it back with release() once drawn. */
  take(): FrameInfo | null {
    const f = this.pending;
    this.pending = null;
    return f;
  }

  /**
   * The run so far, as the worker recorded it (src/host/recorder.ts). Never settles if the worker dies first;
   * the page's error handler says so.
   */
  recording(): Promise<Recording> {
    const id = this.nextRecording++;
    return new Promise((resolve) => {
      this.recordings.set(id, resolve);
      this.send({ type: 'recording', id });
    });
  }

  release(frame: FrameBuffers): void {
    this.send({ type: 'release', frame });
  }

  private readonly onMessage = (event: MessageEvent<FromWorker>) => {
    const m = event.data;
    switch (m.type) {
      case 'ready':
        if (this.pending) this.release(this.pending.frame);
        this.pending = null;
        if (this.events) this.events.ready(m.layout);
        else this.earlyLayout = m.layout;
        return;
      case 'frame':
        if (this.pending) this.release(this.pending.frame);
        this.pending = {
          step: m.step,
          time: m.time,
          paused: m.paused,
          frame: m.frame,
          playback: m.playback ?? null,
        };
        return;
      case 'error':
        if (m.fatal) this.failed(m.message, m.stack);
        else if ((m.request === 'motion' || m.request === 'playback') && this.events?.motionRefused) {
          this.events.motionRefused(m.message);
        } else if (m.request === 'openModel' && this.events?.modelRefused) {
          this.events.modelRefused(m.message);
        } else this.refused(m.message);
        return;
      case 'diverged':
        this.events?.diverged?.(m.message);
        return;
      case 'pushed':
        this.events?.pushed?.(m.push);
        return;
      case 'notice':
        this.events?.notice?.(m.message);
        return;
      case 'recording':
        this.recordings.get(m.id)?.(m.recording);
        this.recordings.delete(m.id);
        return;
      case 'motion':
        this.events?.motion?.(m.motion);
        return;
      case 'model':
        this.events?.model?.(m.model);
        return;
      default:
        unhandled(m);
    }
  };

  private readonly onError = (event: ErrorEvent) => {
    event.preventDefault();
    this.failed(event.message || 'the simulation worker failed to start', '');
  };

  private readonly onMessageError = () => {
    this.failed('a message from the simulation worker could not be read', '');
  };

  terminate(): void {
    this.dead = true;
    this.worker.removeEventListener('message', this.onMessage);
    this.worker.removeEventListener('error', this.onError);
    this.worker.removeEventListener('messageerror', this.onMessageError);
    this.worker.terminate();
  }
}

function showRefusal(events: ClientEvents, message: string): void {
  if (events.rejected) events.rejected(message);
  else events.error(`The simulation refused a message from the page and runs on: ${message}`, '');
}
