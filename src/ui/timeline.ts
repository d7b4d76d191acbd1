// The motion bar on the view: open an OpenSim motion (.mot, .sto) by its file button (or the walking
// sample), then play / pause, scrub, speed and loop it, and close it to give the body back to the simulation.
// It shows the motion time (data-testid="motion-time", data-value in seconds of the file's time) and one line
// saying what is played and how, or why a file was refused. The worker does the playing: this only asks.
import type { MotionInfo } from '../host/protocol.ts';

/** Playback speeds offered (motion seconds per wall second). */
export const PLAYBACK_SPEEDS: readonly number[] = [0.1, 0.25, 0.5, 1, 2];
/** The walking trial shipped with the app (public/motion/), offered as a sample. */
export const SAMPLE_MOTION = 'motion/subject01_walk1_ik.mot';
/** The time's text changes at most this often (ms); its data-value follows every frame. */
const TEXT_INTERVAL_MS = 100;
const PLAY_SYMBOL = '▶';
const PAUSE_SYMBOL = '❚❚';
/** Names listed in the summary before "and N more". */
const LISTED = 6;

export interface TimelineEvents {
  open(file: File): void;
  sample(): void;
  play(playing: boolean): void;
  seek(time: number): void;
  speed(speed: number): void;
  loop(loop: boolean): void;
  close(): void;
}

/** One line on what a motion plays: its span, the unit, the muscles' source, what is not played. */
export function describeMotion(info: MotionInfo): string {
  const list = (names: readonly string[]) =>
    names.length > LISTED
      ? `${names.slice(0, LISTED).join(', ')} and ${names.length - LISTED} more`
      : names.join(', ');
  const parts = [
    `${info.name || 'Motion'}: ${info.start.toFixed(3)}–${info.end.toFixed(3)} s, ${info.rows} rows, ` +
      `${info.played.length} coordinates played (rotations in ${info.inDegrees ? 'degrees' : 'radians'}` +
      `${info.degreesFrom === 'default' ? ', as OpenSim reads a file without an inDegrees line' : ''}).`,
    info.activations === 'file'
      ? "Muscles: the file's activations (the excitations for muscles it lacks), fibers at equilibrium at each pose."
      : 'Muscles: the current excitations, fibers at equilibrium at each pose.',
  ];
  if (info.lacking.length > 0) parts.push(`The body has no ${list(info.lacking)}: not played.`);
  if (info.missing.length > 0) parts.push(`Not in the file, held at their defaults: ${list(info.missing)}.`);
  if (info.unused > 0) {
    parts.push(
      `${info.unused} other column${info.unused === 1 ? '' : 's'} (speeds, markers, forces, ...) not used: ${list(info.unusedSample)}${info.unused > info.unusedSample.length ? ', ...' : ''}.`,
    );
  }
  parts.push(...info.warnings);
  return parts.join(' ');
}

export class Timeline {
  readonly element: HTMLElement;
  private readonly file: HTMLInputElement;
  private readonly controls: HTMLElement;
  private readonly playButton: HTMLButtonElement;
  private readonly scrub: HTMLInputElement;
  private readonly time: HTMLOutputElement;
  private readonly speedSelect: HTMLSelectElement;
  private readonly loopBox: HTMLInputElement;
  private readonly message: HTMLElement;
  private playing = false;
  private dragging = false;
  private lastText = 0;
  private readonly disposers: (() => void)[] = [];

  constructor(doc: Document, events: TimelineEvents) {
    const el = <K extends keyof HTMLElementTagNameMap>(tag: K, text = ''): HTMLElementTagNameMap[K] => {
      const e = doc.createElement(tag);
      e.textContent = text;
      return e;
    };
    const on = (target: EventTarget, type: string, fn: (e: Event) => void) => {
      target.addEventListener(type, fn);
      this.disposers.push(() => target.removeEventListener(type, fn));
    };
    this.element = el('section');
    this.element.className = 'timeline';
    this.element.setAttribute('aria-label', 'Motion playback');

    const open = el('label');
    open.className = 'timeline-open';
    open.append('Open motion…');
    this.file = el('input');
    this.file.type = 'file';
    this.file.accept = '.mot,.sto';
    this.file.dataset.testid = 'motion-file';
    this.file.setAttribute('aria-label', 'Open an OpenSim motion (.mot, .sto)');
    open.append(this.file);
    const sample = el('button', 'Walk sample');
    sample.type = 'button';
    sample.title = "OpenSim's gait2392 example walking trial (inverse kinematics, 0.5–4 s)";
    sample.dataset.testid = 'motion-sample';

    this.controls = el('div');
    this.controls.className = 'timeline-controls';
    this.controls.hidden = true;
    // Symbols, not the words: the panel has its own Play and Pause for the simulation.
    this.playButton = el('button', PAUSE_SYMBOL);
    this.playButton.type = 'button';
    this.playButton.setAttribute('aria-label', 'Pause the motion');
    this.playButton.dataset.testid = 'motion-play';
    this.scrub = el('input');
    this.scrub.type = 'range';
    this.scrub.step = 'any';
    this.scrub.dataset.testid = 'motion-scrub';
    this.scrub.setAttribute('aria-label', 'Motion time');
    this.time = el('output', '–');
    this.time.dataset.testid = 'motion-time';
    this.time.title = "Time in the motion file's own time, s";
    this.speedSelect = el('select');
    this.speedSelect.dataset.testid = 'motion-speed';
    this.speedSelect.setAttribute('aria-label', 'Playback speed');
    for (const s of PLAYBACK_SPEEDS) {
      const o = el('option', `${s}×`);
      o.value = String(s);
      o.selected = s === 1;
      this.speedSelect.append(o);
    }
    const loop = el('label');
    this.loopBox = el('input');
    this.loopBox.type = 'checkbox';
    this.loopBox.checked = true;
    this.loopBox.dataset.testid = 'motion-loop';
    loop.append(this.loopBox, ' loop');
    const close = el('button', 'Close');
    close.type = 'button';
    close.title = 'Close the motion: the simulation runs on from where it was';
    close.dataset.testid = 'motion-close';
    this.controls.append(this.playButton, this.scrub, this.time, this.speedSelect, loop, close);

    this.message = el('p');
    this.message.className = 'timeline-message';
    this.message.dataset.testid = 'motion-message';
    this.message.setAttribute('role', 'status');
    this.message.hidden = true;
    open.title = 'Open an OpenSim .mot or .sto (or drop one on the page)';
    this.element.append(open, sample, this.controls, this.message);

    on(this.file, 'change', () => {
      const f = this.file.files?.[0];
      if (f) events.open(f);
      // The same file chosen again (after an edit on disk) is a change too.
      this.file.value = '';
    });
    on(sample, 'click', () => events.sample());
    on(this.playButton, 'click', () => events.play(!this.playing));
    on(this.scrub, 'pointerdown', () => {
      this.dragging = true;
    });
    const release = () => {
      this.dragging = false;
    };
    on(this.scrub, 'pointerup', release);
    on(this.scrub, 'change', release);
    on(this.scrub, 'input', () => events.seek(Number(this.scrub.value)));
    on(this.speedSelect, 'change', () => events.speed(Number(this.speedSelect.value)));
    on(this.loopBox, 'change', () => events.loop(this.loopBox.checked));
    on(close, 'click', () => events.close());
  }

  /** Whether a motion is open (its controls showing). */
  get isOpen(): boolean {
    return !this.controls.hidden;
  }

  /** A motion opened: the controls for its span, and the line on what is played. */
  setMotion(info: MotionInfo): void {
    this.controls.hidden = false;
    this.element.classList.add('open');
    this.scrub.min = String(info.start);
    this.scrub.max = String(info.end);
    this.scrub.value = String(info.start);
    this.show(describeMotion(info), false);
  }

  /** Why a motion could not be opened (the simulation runs on as it was). */
  setError(message: string): void {
    this.show(message, true);
  }

  /** A note that is no error (e.g. a file being read). */
  setNote(message: string): void {
    this.show(message, false);
  }

  private show(message: string, error: boolean): void {
    this.message.classList.toggle('error', error);
    this.message.textContent = message;
    this.message.hidden = false;
    // With something to say the bar spans the view; idle it is two buttons in the corner.
    this.element.classList.add('open');
  }

  /** No motion open: the controls go. */
  closed(): void {
    this.controls.hidden = true;
    this.time.textContent = '–';
    delete this.time.dataset.value;
    this.setNote('Motion closed: the simulation runs on from where it was.');
  }

  /** The frame's playback state: time (s, file time) and whether it plays. `now`: wall ms, for the text. */
  update(playback: { readonly time: number; readonly playing: boolean }, now: number): void {
    this.time.dataset.value = String(playback.time);
    if (!playback.playing || now - this.lastText >= TEXT_INTERVAL_MS) {
      this.time.textContent = `${playback.time.toFixed(3)} s`;
      this.lastText = now;
    }
    if (!this.dragging) this.scrub.value = String(playback.time);
    if (playback.playing !== this.playing) {
      this.playing = playback.playing;
      this.playButton.textContent = playback.playing ? PAUSE_SYMBOL : PLAY_SYMBOL;
      this.playButton.setAttribute('aria-label', playback.playing ? 'Pause the motion' : 'Play the motion');
    }
    this.playButton.dataset.playing = String(playback.playing);
  }

  dispose(): void {
    for (const d of this.disposers) d();
    this.element.remove();
  }
}
