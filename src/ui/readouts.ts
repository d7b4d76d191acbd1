// Joint angles of both legs in degrees (OpenSim signs), the simulated time, steps/s and fps. Each value cell
// carries data-coordinate and a data-value with the full-precision number, for tests and scripts.

/** The leg coordinates shown, by row: [label, right, left]. */
export const READOUT_ROWS: readonly (readonly [string, string, string])[] = [
  ['Hip flexion', 'hip_flexion_r', 'hip_flexion_l'],
  ['Hip adduction', 'hip_adduction_r', 'hip_adduction_l'],
  ['Hip rotation', 'hip_rotation_r', 'hip_rotation_l'],
  ['Knee', 'knee_angle_r', 'knee_angle_l'],
  ['Ankle', 'ankle_angle_r', 'ankle_angle_l'],
];

/** The row the ragdoll has on subtalar feet only (its cells exist only while it is shown). */
export const SUBTALAR_ROW = ['Subtalar', 'subtalar_angle_r', 'subtalar_angle_l'] as const;

export const DEG_PER_RAD = 180 / Math.PI;

/** Degrees for display and data-value: the conversion happens here, at the UI edge, and nowhere else. */
export function toDegrees(rad: number): number {
  return rad * DEG_PER_RAD;
}

export class Readouts {
  readonly element: HTMLElement;
  private readonly cells = new Map<string, HTMLTableCellElement>();
  private readonly time: HTMLElement;
  private readonly stepsPerSecond: HTMLElement;
  private readonly fps: HTMLElement;
  private readonly step: HTMLElement;
  private readonly com: HTMLElement;
  private readonly body: HTMLTableSectionElement;
  private subtalarRow: HTMLTableRowElement | null = null;

  constructor(doc: Document) {
    const el = (tag: string, text = '') => {
      const e = doc.createElement(tag);
      e.textContent = text;
      return e;
    };
    this.element = el('section');
    this.element.className = 'readouts';
    const table = el('table') as HTMLTableElement;
    const head = table.createTHead().insertRow();
    for (const t of ['deg', 'R', 'L']) head.append(el('th', t));
    this.body = table.createTBody();
    for (const row of READOUT_ROWS) this.addRow(row);
    const stats = el('dl');
    const stat = (label: string, testid: string) => {
      const dd = el('dd', '–');
      dd.dataset.testid = testid;
      stats.append(el('dt', label), dd);
      return dd;
    };
    this.time = stat('t (s)', 'sim-time');
    this.step = stat('step', 'sim-step');
    this.com = stat('COM height (m)', 'com-height');
    this.stepsPerSecond = stat('steps/s', 'steps-per-second');
    this.fps = stat('fps', 'fps');
    this.element.append(table, stats);
  }

  private addRow([label, right, left]: readonly [string, string, string]): HTMLTableRowElement {
    const doc = this.element.ownerDocument;
    const row = this.body.insertRow();
    const th = doc.createElement('th');
    th.textContent = label;
    row.append(th);
    for (const name of [right, left]) {
      const cell = row.insertCell();
      cell.dataset.coordinate = name;
      cell.textContent = '–';
      this.cells.set(name, cell);
    }
    return row;
  }

  /** Shows the subtalar angles' row (on subtalar feet) or takes it away, cells and all. */
  showSubtalar(on: boolean): void {
    if (on === (this.subtalarRow !== null)) return;
    if (on) {
      this.subtalarRow = this.addRow(SUBTALAR_ROW);
      return;
    }
    this.subtalarRow!.remove();
    this.subtalarRow = null;
    this.cells.delete(SUBTALAR_ROW[1]);
    this.cells.delete(SUBTALAR_ROW[2]);
  }

  /** The physics step (s), shown on the time readout as data-dt. */
  setStep(dt: number): void {
    this.time.dataset.dt = String(dt);
  }

  /**
   * Coordinates (rad) in `names` order. The data-value attributes follow every frame (no repaint); the text
   * only when `text` is set (the app does that about ten times a second and on a paused frame): text that
   * changes makes the browser repaint it, and that cost frames in a software-rendered page.
   */
  update(
    names: readonly string[],
    coordinates: Float64Array,
    time: number,
    step: number,
    text = true,
    /** The whole body's centre of mass height above the floor, m (NaN: no floor). */
    comHeight = Number.NaN,
  ): void {
    this.com.dataset.value = String(comHeight);
    for (let i = 0; i < names.length; i++) {
      const cell = this.cells.get(names[i]!);
      if (!cell) continue;
      const deg = toDegrees(coordinates[i]!);
      cell.dataset.value = String(deg);
      if (text) cell.textContent = deg.toFixed(1);
    }
    this.time.dataset.value = String(time);
    this.step.dataset.value = String(step);
    if (!text) return;
    this.time.textContent = time.toFixed(3);
    this.com.textContent = Number.isFinite(comHeight) ? comHeight.toFixed(3) : '–';
    this.step.textContent = String(step);
  }

  /** Frames shown with new simulation content since the page opened, as data-frames on the fps readout. */
  frames(count: number): void {
    this.fps.dataset.frames = String(count);
  }

  rates(stepsPerSecond: number, fps: number): void {
    this.stepsPerSecond.dataset.value = String(stepsPerSecond);
    this.stepsPerSecond.textContent = stepsPerSecond.toFixed(0);
    this.fps.dataset.value = String(fps);
    this.fps.textContent = fps.toFixed(0);
  }
}
