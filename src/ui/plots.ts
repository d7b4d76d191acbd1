// uPlot charts: strip charts of the joint angles and of the selected muscle (activation, force, fiber length,
// under the muscle model that runs), and the selected muscle's active force-length and force-velocity curves in
// all three muscle models with its live operating point under the running one. Each has a legend with units
// that shows the values under the pointer, and the charts fold away.
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import type { ModelInfo } from '../host/protocol.ts';
import {
  LENGTH_RANGE,
  lengthCurves,
  type MuscleCurves,
  type OperatingPoint,
  operatingPoint,
  VELOCITY_RANGE,
  velocityCurves,
} from './curves.ts';
import {
  coordinateLabel,
  defaultPlotted,
  LEFT_DASH,
  MAX_PLOTTED,
  OKABE_ITO,
  type PlotSeries,
  plotSeries,
} from './plotCoordinates.ts';
import { toDegrees } from './readouts.ts';

export { OKABE_ITO };

/** Simulated seconds a strip chart shows. */
export const STRIP_SECONDS = 8;
/** Strip charts keep at most this many samples (one per plotted frame). */
const MAX_SAMPLES = 1200;
/** Shortest simulated time between two strip samples (s): 30 a second, 240 over the strip. */
const SAMPLE_SPACING = 1 / 30;

/** Dashed lines (the left legs, the fiber length) tell series apart without telling colours apart. */
const DASH = LEFT_DASH;

/** gait2392's strip: hip flexion, knee, ankle, a colour a joint, the left leg dashed. */
const RAGDOLL_SERIES: readonly PlotSeries[] = [
  { name: 'hip_flexion_r', label: 'Hip R', colour: OKABE_ITO.orange, dash: undefined, unit: 'deg' },
  { name: 'hip_flexion_l', label: 'Hip L', colour: OKABE_ITO.orange, dash: DASH, unit: 'deg' },
  { name: 'knee_angle_r', label: 'Knee R', colour: OKABE_ITO.skyBlue, dash: undefined, unit: 'deg' },
  { name: 'knee_angle_l', label: 'Knee L', colour: OKABE_ITO.skyBlue, dash: DASH, unit: 'deg' },
  { name: 'ankle_angle_r', label: 'Ankle R', colour: OKABE_ITO.reddishPurple, dash: undefined, unit: 'deg' },
  { name: 'ankle_angle_l', label: 'Ankle L', colour: OKABE_ITO.reddishPurple, dash: DASH, unit: 'deg' },
];
const RAGDOLL_TITLE = 'Joint angles: hip flexion, knee, ankle';

/** Chart size, CSS px (two columns of two under the view; narrower on a narrow screen). */
export const PLOT_WIDTH = 350;
const PLOT_HEIGHT = 120;
/** Strip charts' x range: the data's, but never narrower than a second. */
const stripRange = (_u: uPlot, min: number, max: number): [number, number] => [min, Math.max(max, min + 1)];

/** Charts, in drawNext's order: joint angles, selected muscle, force-length, force-velocity. */
const CHARTS = 4;

/** The three muscle models' curves: label and colour, in MuscleCurves order. */
const MODEL_SERIES = [
  ['thelen', 'Thelen', OKABE_ITO.orange],
  ['millard', 'Millard', OKABE_ITO.skyBlue],
  ['degroote', 'De Groote', OKABE_ITO.reddishPurple],
] as const;
const MODEL_LABEL = { thelen: 'Thelen 2003', millard: 'Millard 2012', degroote: 'De Groote 2016' } as const;

const AXIS = {
  stroke: '#c8ccd4',
  grid: { stroke: '#3a404a', width: 1 },
  ticks: { stroke: '#3a404a' },
  font: '10px system-ui, sans-serif',
  labelFont: '11px system-ui, sans-serif',
  labelSize: 14,
  labelGap: 0,
};
/** The x axes: tick values in 28 px (uPlot's default is 50) and the label under them. */
const X_AXIS = { ...AXIS, size: 28 };

/**
 * A legend value: the number to `digits` decimals with its unit (a degree sign sits on the number), a dash where
 * there is none.
 */
export function formatValue(v: number | null | undefined, digits: number, unit: string): string {
  if (v === null || v === undefined || !Number.isFinite(v)) return '–';
  const fixed = v.toFixed(digits);
  // No "-0.0": a value that rounds to zero shows as zero.
  const text = /^-0\.?0*$/.test(fixed) ? fixed.slice(1) : fixed;
  return unit === '' ? text : unit === '°' ? `${text}°` : `${text} ${unit}`;
}
const valueIn =
  (digits: number, unit: string) =>
  (_u: uPlot, v: number | null): string =>
    formatValue(v, digits, unit);

/** Strip lines without a dot at each sample (uPlot draws them where samples are sparse): less to raster. */
const LINE = { width: 1.5, points: { show: false } };

/** The pointer: a vertical hair only (the legend gives the values). */
const CURSOR = { y: false };

export interface MuscleSample {
  readonly activation: number;
  readonly force: number;
  readonly fiberLength: number;
}

class Strip {
  readonly time: number[] = [];
  readonly series: number[][];
  constructor(n: number) {
    this.series = Array.from({ length: n }, () => []);
  }
  push(t: number, values: readonly number[]): void {
    const last = this.time[this.time.length - 1];
    if (last !== undefined && t < last) this.clear();
    // At most one sample a SAMPLE_SPACING of simulated time: the chart's polylines cost their vertices to raster.
    else if (last !== undefined && t - last < SAMPLE_SPACING) return;
    this.time.push(t);
    for (let i = 0; i < values.length; i++) this.series[i]!.push(values[i]!);
    while (this.time.length > MAX_SAMPLES || t - this.time[0]! > STRIP_SECONDS) {
      this.time.shift();
      for (const s of this.series) s.shift();
    }
  }
  clear(): void {
    this.time.length = 0;
    for (const s of this.series) s.length = 0;
  }
  /** The time and the series at `columns` (-1: a series of gaps). */
  data(columns?: readonly number[]): uPlot.AlignedData {
    if (!columns) return [this.time, ...this.series];
    return [this.time, ...columns.map((c) => (c < 0 ? this.time.map(() => null) : this.series[c]!))];
  }
}

/** The angle strip's chart options for these lines: degrees on the left, metres (translations) on the right. */
function angleOptions(series: readonly PlotSeries[], title: string, width: number): uPlot.Options {
  const deg = series.some((s) => s.unit === 'deg') || series.length === 0;
  const m = series.some((s) => s.unit === 'm');
  return {
    width,
    height: PLOT_HEIGHT,
    title,
    scales: { x: { time: false, range: stripRange }, ...(m ? { m: {} } : {}) },
    axes: [
      { ...X_AXIS, label: 't (s)' },
      ...(deg ? [{ ...AXIS, label: 'angle (deg)' }] : []),
      ...(m
        ? [
            deg
              ? { ...AXIS, scale: 'm', side: 1, grid: { show: false }, label: 'translation (m)' }
              : { ...AXIS, scale: 'm', label: 'translation (m)' },
          ]
        : []),
    ],
    series: [
      { label: 't', value: valueIn(2, 's') },
      ...series.map(({ label, colour, dash, unit }) => ({
        label,
        stroke: colour,
        ...LINE,
        ...(dash ? { dash: [...dash] } : {}),
        ...(unit === 'm' ? { scale: 'm', value: valueIn(3, 'm') } : { value: valueIn(1, '°') }),
      })),
    ],
    cursor: CURSOR,
    legend: { show: true, live: true },
  };
}

export class Plots {
  /** The fold (a details element: its summary opens and closes the charts). */
  readonly element: HTMLDetailsElement;
  /** The charts' grid inside the fold. */
  private readonly grid: HTMLElement;
  private readonly resize: ResizeObserver;
  private angles: uPlot;
  /** The angle strip's cell: its chart (rebuilt when the lines change) and, for a loaded model, the chooser. */
  private readonly angleCell: HTMLElement;
  /** The lines drawn and the title, as the chart was built (a rebuild only when they change). */
  private angleSeries: readonly PlotSeries[] = RAGDOLL_SERIES;
  private angleTitle = RAGDOLL_TITLE;
  /** The layout's coordinates, how each is shown (deg for rotations, m for translations) and the drawn columns. */
  private coordinateNames: readonly string[] = [];
  private translational: boolean[] = [];
  private readonly sample: number[] = [];
  /** A loaded model's coordinates the strip plots (kept over its restarts), and the chooser; null: gait2392. */
  private chosen: { key: string; info: ModelInfo; names: string[] } | null = null;
  private chooser: HTMLDetailsElement | null = null;
  private chooserDisposer: (() => void) | null = null;
  private readonly muscle: uPlot;
  private readonly length: uPlot;
  private readonly velocity: uPlot;
  private angleStrip = new Strip(0);
  private readonly muscleStrip = new Strip(3);
  private params: MuscleCurves | null = null;
  /** The selected muscle's optimal fiber length (m; NaN: not known), or null: no muscle selected. */
  private selectedLopt: number | null = null;
  private curveActivation = Number.NaN;
  private lastFiber: { time: number; length: number } | null = null;
  private fiberVelocity = 0;
  private operating: OperatingPoint | null = null;
  private operatingActivation = 0;
  private lengthCurve: ReturnType<typeof lengthCurves> | null = null;
  private velocityCurve: ReturnType<typeof velocityCurves> | null = null;
  /** The chart drawNext redraws. */
  private next = 0;

  /** @param open the charts start unfolded (a narrow screen starts with them folded). */
  constructor(doc: Document, open = true) {
    this.element = doc.createElement('details');
    this.element.className = 'plots-fold';
    this.element.open = open;
    const summary = doc.createElement('summary');
    summary.textContent = 'Plots';
    summary.dataset.testid = 'plots-toggle';
    this.grid = doc.createElement('section');
    this.grid.className = 'plots';
    this.element.append(summary, this.grid);
    const box = () => {
      const d = doc.createElement('div');
      d.className = 'plot';
      this.grid.append(d);
      return d;
    };
    const size = { width: PLOT_WIDTH, height: PLOT_HEIGHT };
    this.angleCell = box();
    this.angles = new uPlot(
      angleOptions(RAGDOLL_SERIES, RAGDOLL_TITLE, PLOT_WIDTH),
      this.angleStrip.data(RAGDOLL_SERIES.map(() => -1)),
      this.angleCell,
    );
    this.angles.root.dataset.testid = 'angle-plot';
    this.muscle = new uPlot(
      {
        ...size,
        title: 'Selected muscle',
        scales: { x: { time: false, range: stripRange }, u: { range: [0, 1.6] }, N: {} },
        axes: [
          { ...X_AXIS, label: 't (s)' },
          { ...AXIS, scale: 'u', label: 'a, L/Lopt (1)' },
          { ...AXIS, scale: 'N', side: 1, grid: { show: false }, label: 'force (N)' },
        ],
        series: [
          { label: 't', value: valueIn(2, 's') },
          {
            label: 'activation',
            stroke: OKABE_ITO.bluishGreen,
            scale: 'u',
            ...LINE,
            value: valueIn(3, ''),
          },
          {
            label: 'L/Lopt',
            stroke: OKABE_ITO.skyBlue,
            scale: 'u',
            ...LINE,
            dash: DASH,
            value: valueIn(3, ''),
          },
          { label: 'force', stroke: OKABE_ITO.vermillion, scale: 'N', ...LINE, value: valueIn(0, 'N') },
        ],
        cursor: CURSOR,
        legend: { show: true, live: true },
      },
      this.muscleStrip.data(),
      box(),
    );
    const point = {
      stroke: OKABE_ITO.yellow,
      width: 0,
      points: { show: true, size: 9, fill: OKABE_ITO.yellow },
    };
    this.length = new uPlot(
      {
        ...size,
        title: 'Active force-length a fL (and passive, total)',
        scales: { x: { time: false, range: [...LENGTH_RANGE] }, y: { range: [0, 1.6] } },
        axes: [
          { ...X_AXIS, label: 'fiber length L/Lopt (1)' },
          { ...AXIS, label: 'force F/Fmax (1)' },
        ],
        series: [
          { label: 'L/Lopt', value: valueIn(2, '') },
          ...MODEL_SERIES.map(([, label, stroke]) => ({
            label: label,
            stroke,
            width: 1.5,
            spanGaps: true,
            value: valueIn(3, ''),
          })),
          { label: 'fPE', stroke: OKABE_ITO.bluishGreen, width: 1, spanGaps: true, value: valueIn(3, '') },
          {
            label: 'total',
            stroke: '#c8ccd4',
            width: 1,
            dash: [4, 3],
            spanGaps: true,
            value: valueIn(3, ''),
          },
          { label: 'now', ...point, value: valueIn(3, '') },
        ],
        cursor: CURSOR,
        legend: { show: true, live: true },
      },
      [[], [], [], [], [], [], []],
      box(),
    );
    this.velocity = new uPlot(
      {
        ...size,
        title: 'Force-velocity fV',
        scales: { x: { time: false, range: [...VELOCITY_RANGE] }, y: { range: [0, 1.8] } },
        axes: [
          { ...X_AXIS, label: 'fiber velocity v/(vmax Lopt) (1)' },
          { ...AXIS, label: 'fV (1)' },
        ],
        series: [
          { label: 'v/vmax', value: valueIn(2, '') },
          ...MODEL_SERIES.map(([, label, stroke]) => ({
            label: label,
            stroke,
            width: 1.5,
            spanGaps: true,
            value: valueIn(3, ''),
          })),
          { label: 'now', ...point, value: valueIn(3, '') },
        ],
        cursor: CURSOR,
        legend: { show: true, live: true },
      },
      [[], [], [], [], []],
      box(),
    );
    // Charts as wide as their cell where the layout gives them less than PLOT_WIDTH (a phone's single column).
    this.resize = new ResizeObserver(() => this.fit());
    this.resize.observe(this.grid);
  }

  private fit(): void {
    for (const chart of this.charts()) {
      const cell = chart.root.parentElement;
      if (!cell || cell.clientWidth === 0) continue;
      const width = Math.min(PLOT_WIDTH, Math.floor(cell.clientWidth));
      if (width !== chart.width) chart.setSize({ width, height: PLOT_HEIGHT });
    }
  }

  private charts(): uPlot[] {
    return [this.angles, this.muscle, this.length, this.velocity];
  }

  /**
   * The layout's coordinates (frame order). `model`: a loaded model's, whose strip plots the coordinates chosen
   * for it (at first defaultPlotted's, kept over its restarts) with a chooser; null: gait2392's hip, knee, ankle.
   */
  setCoordinates(names: readonly string[], model: ModelInfo | null = null): void {
    this.coordinateNames = names;
    const motion = new Map(model?.coordinates.map((c) => [c.name, c.motionType]) ?? []);
    this.translational = names.map((n) => motion.get(n) === 'translational');
    this.angleStrip = new Strip(names.length);
    if (!model) {
      this.removeChooser();
      this.showAngles(RAGDOLL_SERIES, RAGDOLL_TITLE);
      return;
    }
    const key = `${model.name}\n${model.coordinates.map((c) => c.name).join(',')}`;
    if (this.chosen?.key !== key) this.chosen = { key, info: model, names: defaultPlotted(model) };
    this.chosen.info = model;
    this.showChosen();
    this.showChooser();
  }

  /** Plots these of the loaded model's coordinates (at most MAX_PLOTTED; names it lacks left out). */
  choose(names: readonly string[]): void {
    const chosen = this.chosen;
    if (!chosen || !this.chooser) return;
    const known = new Set(chosen.info.coordinates.map((c) => c.name));
    chosen.names = plotSeries(
      chosen.info.coordinates,
      names.filter((n) => known.has(n)),
    )
      .slice(0, MAX_PLOTTED)
      .map((c) => c.name);
    this.showChosen();
    this.showChooser();
  }

  private showChosen(): void {
    const chosen = this.chosen!;
    const series = plotSeries(chosen.info.coordinates, chosen.names);
    const units = [...new Set(series.map((c) => c.unit))].join(', ');
    this.showAngles(series, `Coordinates${units ? ` (${units})` : ''}`);
  }

  /** The angle chart for these lines: rebuilt (the old one destroyed) when they changed, then filled. */
  private showAngles(series: readonly PlotSeries[], title: string): void {
    const same =
      title === this.angleTitle &&
      series.length === this.angleSeries.length &&
      series.every((c, i) => JSON.stringify(c) === JSON.stringify(this.angleSeries[i]));
    if (!same) {
      const width = this.angles.width;
      this.angles.destroy();
      this.angleSeries = series;
      this.angleTitle = title;
      this.angles = new uPlot(
        angleOptions(series, title, width),
        this.angleStrip.data(this.angleColumns()),
        this.angleCell,
      );
      this.angleCell.prepend(this.angles.root);
      this.angles.root.dataset.testid = 'angle-plot';
    } else {
      this.angles.setData(this.angleStrip.data(this.angleColumns()));
    }
    // Each line's legend row names its coordinate (OpenSim's name, also as its tooltip).
    const rows = this.angles.root.querySelectorAll<HTMLElement>('.u-legend .u-series');
    series.forEach((c, i) => {
      const row = rows[i + 1];
      if (!row) return;
      row.dataset.plotCoordinate = c.name;
      row.title = c.name;
    });
  }

  /** The strip's columns of the drawn lines (-1: a coordinate the layout lacks). */
  private angleColumns(): number[] {
    return this.angleSeries.map((c) => this.coordinateNames.indexOf(c.name));
  }

  /** The loaded model's chooser under the angle strip: a box per coordinate, at most MAX_PLOTTED ticked. */
  private showChooser(): void {
    const chosen = this.chosen!;
    if (this.chooser?.dataset.key !== chosen.key) {
      this.removeChooser();
      this.chooser = this.buildChooser(chosen.info, chosen.key);
      this.angleCell.append(this.chooser);
    }
    const ticked = new Set(chosen.names);
    const summary = this.chooser.querySelector('summary')!;
    summary.textContent = `Coordinates plotted: ${ticked.size} of ${chosen.info.coordinates.length}`;
    for (const box of this.chooser.querySelectorAll<HTMLInputElement>('input[data-plot-coordinate]')) {
      box.checked = ticked.has(box.dataset.plotCoordinate!);
      box.disabled = !box.checked && ticked.size >= MAX_PLOTTED;
    }
  }

  private buildChooser(info: ModelInfo, key: string): HTMLDetailsElement {
    const doc = this.angleCell.ownerDocument;
    const details = doc.createElement('details');
    details.className = 'plot-chooser';
    details.dataset.testid = 'plot-chooser';
    details.dataset.key = key;
    const summary = doc.createElement('summary');
    summary.className = 'plot-chooser-summary';
    const list = doc.createElement('div');
    list.className = 'plot-chooser-list';
    const reset = doc.createElement('button');
    reset.type = 'button';
    reset.textContent = 'Default';
    reset.title = "The model's default lines: each joint its muscles cross, both sides";
    reset.addEventListener('click', () => this.choose(defaultPlotted(info)));
    const note = doc.createElement('span');
    note.className = 'plot-chooser-note';
    note.textContent = `at most ${MAX_PLOTTED} lines`;
    const head = doc.createElement('div');
    head.className = 'plot-chooser-head';
    head.append(reset, note);
    list.append(head);
    for (const c of info.coordinates) {
      const label = doc.createElement('label');
      const box = doc.createElement('input');
      box.type = 'checkbox';
      box.dataset.plotCoordinate = c.name;
      box.addEventListener('change', () => {
        const names = this.chosen?.names ?? [];
        this.choose(box.checked ? [...names, c.name] : names.filter((n) => n !== c.name));
      });
      const unit = c.motionType === 'translational' ? 'm' : 'deg';
      const extra = [unit, c.locked ? 'locked' : '', c.dependent ? 'dependent' : ''].filter((t) => t !== '');
      label.append(box, ` ${coordinateLabel(c.name)} · ${c.name} (${extra.join(', ')})`);
      list.append(label);
    }
    details.append(summary, list);
    // Its list lies over the strip like a menu: a press anywhere else closes it.
    const outside = (e: PointerEvent) => {
      if (details.open && !details.contains(e.target as Node)) details.open = false;
    };
    doc.addEventListener('pointerdown', outside);
    this.chooserDisposer = () => doc.removeEventListener('pointerdown', outside);
    return details;
  }

  private removeChooser(): void {
    this.chooserDisposer?.();
    this.chooserDisposer = null;
    this.chooser?.remove();
    this.chooser = null;
  }

  /**
   * The muscle whose strip and curves are shown (null: none), in the three models and which one runs. A loaded
   * model's muscle has no curves (params null: those are gait2392's) and gives its optimal fiber length (m) for
   * the strip's L/Lopt.
   */
  selectMuscle(
    label: string | null,
    params: MuscleCurves | null,
    optimalFiberLength: number | null = params?.thelen.optimalFiberLength ?? null,
  ): void {
    this.params = label ? params : null;
    this.selectedLopt = label ? (optimalFiberLength ?? Number.NaN) : null;
    this.curveActivation = Number.NaN;
    this.lastFiber = null;
    this.fiberVelocity = 0;
    this.muscleStrip.clear();
    this.muscle.setData(this.muscleStrip.data());
    const title = this.muscle.root.querySelector('.u-title');
    if (title)
      title.textContent = label
        ? params
          ? `${label} · ${MODEL_LABEL[params.current]}`
          : label
        : 'Selected muscle (click one)';
    this.muscle.root.dataset.muscleModel = this.params?.current ?? '';
    delete this.muscle.root.dataset.force;
    if (!this.params) {
      this.length.setData([[], [], [], [], [], [], []]);
      this.velocity.setData([[], [], [], [], []]);
    }
  }

  /** Adds a frame's values to the strips (time in s, coordinates in rad). */
  push(time: number, coordinates: Float64Array, muscle: MuscleSample | null): void {
    const sample = this.sample;
    sample.length = this.coordinateNames.length;
    for (let i = 0; i < sample.length; i++)
      sample[i] = this.translational[i] ? coordinates[i]! : toDegrees(coordinates[i]!);
    this.angleStrip.push(time, sample);
    const lopt = this.selectedLopt;
    if (!muscle || lopt === null) return;
    // The selected muscle's force now (N), for tests: the strip's last value.
    this.muscle.root.dataset.force = String(muscle.force);
    this.muscleStrip.push(time, [muscle.activation, muscle.fiberLength / lopt, muscle.force]);
    if (!this.params) return;
    // Fiber velocity from successive frames (the frames carry lengths, not velocities).
    if (this.lastFiber && time > this.lastFiber.time) {
      this.fiberVelocity = (muscle.fiberLength - this.lastFiber.length) / (time - this.lastFiber.time);
    } else if (this.lastFiber && time < this.lastFiber.time) {
      this.fiberVelocity = 0;
    }
    this.lastFiber = { time, length: muscle.fiberLength };
    this.operating = operatingPoint(this.params, muscle.activation, muscle.fiberLength, this.fiberVelocity);
    this.operatingActivation = muscle.activation;
  }

  /**
   * Redraws the next chart in turn (one a call, so that a frame redraws at most one chart): called every
   * interval / 4, each chart is redrawn every interval.
   */
  drawNext(): void {
    // Folded charts are not drawn; unfolded, each is redrawn within a PLOT_INTERVAL.
    if (!this.element.open) return;
    this.drawChart(this.next);
    this.next = (this.next + 1) % CHARTS;
  }

  private drawChart(i: number): void {
    if (i === 0) {
      this.angles.setData(this.angleStrip.data(this.angleColumns()));
      this.markLast();
      return;
    }
    if (i === 1) {
      if (this.selectedLopt !== null) this.muscle.setData(this.muscleStrip.data());
      return;
    }
    if (!this.params) return;
    const op = this.operating;
    if (!op) return;
    // The curves depend on activation: resample only when it moved visibly.
    const a = this.operatingActivation;
    if (!(Math.abs(a - this.curveActivation) < 0.005)) {
      this.curveActivation = a;
      this.lengthCurve = lengthCurves(this.params, a);
      this.velocityCurve = velocityCurves(this.params, a);
    }
    if (i === 2) {
      const lc = this.lengthCurve!;
      this.length.setData(
        withPoint(
          lc.lceN,
          [lc.thelen, lc.millard, lc.degroote, lc.passive, lc.total],
          op.lceN,
          op.lengthForce,
        ),
      );
    } else {
      const vc = this.velocityCurve!;
      this.velocity.setData(withPoint(vc.vN, [vc.thelen, vc.millard, vc.degroote], op.vN, op.fv));
    }
  }

  /** For tests and scripts: the strip's sample count and each line's newest value on its legend row (data-last). */
  private markLast(): void {
    const strip = this.angleStrip;
    this.angles.root.dataset.samples = String(strip.time.length);
    const rows = this.angles.root.querySelectorAll<HTMLElement>('.u-legend .u-series');
    this.angleColumns().forEach((c, i) => {
      const row = rows[i + 1];
      if (row) row.dataset.last = String(c < 0 ? Number.NaN : (strip.series[c]!.at(-1) ?? Number.NaN));
    });
  }

  dispose(): void {
    this.removeChooser();
    this.resize.disconnect();
    for (const p of this.charts()) p.destroy();
    this.element.remove();
  }
}

/**
 * Curves sampled at xs plus one operating point: uPlot wants one sorted x array, so the point's x is merged in
 * (the curves get null there, the point series has a value only there).
 */
function withPoint(xs: number[], curves: number[][], px: number, py: number): uPlot.AlignedData {
  const x = Math.min(Math.max(px, xs[0]!), xs[xs.length - 1]!);
  let at = xs.findIndex((v) => v > x);
  if (at < 0) at = xs.length;
  const outX = [...xs.slice(0, at), x, ...xs.slice(at)];
  const outCurves = curves.map((c) => [...c.slice(0, at), null, ...c.slice(at)]);
  const point: (number | null)[] = outX.map(() => null);
  point[at] = py;
  return [outX, ...outCurves, point] as uPlot.AlignedData;
}
