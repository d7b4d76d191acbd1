// uPlot charts: strip charts of the joint angles and of the selected muscle (activation, force, fiber length,
// under the muscle model that runs), and the selected muscle's active force-length and force-velocity curves in
// all three muscle models with its live operating point under the running one.
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import {
  LENGTH_RANGE,
  lengthCurves,
  type MuscleCurves,
  type OperatingPoint,
  operatingPoint,
  VELOCITY_RANGE,
  velocityCurves,
} from './curves.ts';
import { toDegrees } from './readouts.ts';

/** Simulated seconds a strip chart shows. */
export const STRIP_SECONDS = 8;
/** Strip charts keep at most this many samples (one per plotted frame). */
const MAX_SAMPLES = 1200;
/** Shortest simulated time between two strip samples (s): 30 a second, 240 over the strip. */
const SAMPLE_SPACING = 1 / 30;

const ANGLE_SERIES: readonly (readonly [string, string, string])[] = [
  ['hip_flexion_r', 'Hip flex R', '#e8a33d'],
  ['hip_flexion_l', 'Hip flex L', '#8f6a2f'],
  ['knee_angle_r', 'Knee R', '#4fb3e8'],
  ['knee_angle_l', 'Knee L', '#2f6f8f'],
  ['ankle_angle_r', 'Ankle R', '#c678dd'],
  ['ankle_angle_l', 'Ankle L', '#7d4a8c'],
];

/** Chart size, CSS px (two columns of two under the view). */
const PLOT_WIDTH = 350;
const PLOT_HEIGHT = 125;
/** Strip charts' x range: the data's, but never narrower than a second. */
const stripRange = (_u: uPlot, min: number, max: number): [number, number] => [min, Math.max(max, min + 1)];

/** Charts, in drawNext's order: joint angles, selected muscle, force-length, force-velocity. */
const CHARTS = 4;

/** The three muscle models' curves: label and colour, in MuscleCurves order. */
const MODEL_SERIES = [
  ['thelen', 'Thelen', '#6fd06f'],
  ['millard', 'Millard', '#e8a33d'],
  ['degroote', 'De Groote', '#c678dd'],
] as const;
const MODEL_LABEL = { thelen: 'Thelen 2003', millard: 'Millard 2012', degroote: 'De Groote 2016' } as const;

const AXIS = { stroke: '#c8ccd4', grid: { stroke: '#3a404a', width: 1 }, ticks: { stroke: '#3a404a' } };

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
  data(): uPlot.AlignedData {
    return [this.time, ...this.series];
  }
}

export class Plots {
  readonly element: HTMLElement;
  private readonly angles: uPlot;
  private readonly muscle: uPlot;
  private readonly length: uPlot;
  private readonly velocity: uPlot;
  private readonly angleStrip = new Strip(ANGLE_SERIES.length);
  private readonly muscleStrip = new Strip(3);
  private angleIndex: number[] = [];
  private params: MuscleCurves | null = null;
  private curveActivation = Number.NaN;
  private lastFiber: { time: number; length: number } | null = null;
  private fiberVelocity = 0;
  private operating: OperatingPoint | null = null;
  private operatingActivation = 0;
  private lengthCurve: ReturnType<typeof lengthCurves> | null = null;
  private velocityCurve: ReturnType<typeof velocityCurves> | null = null;
  /** The chart drawNext redraws. */
  private next = 0;

  constructor(doc: Document) {
    this.element = doc.createElement('section');
    this.element.className = 'plots';
    const box = () => {
      const d = doc.createElement('div');
      d.className = 'plot';
      this.element.append(d);
      return d;
    };
    const size = { width: PLOT_WIDTH, height: PLOT_HEIGHT };
    this.angles = new uPlot(
      {
        ...size,
        title: 'Joint angles (deg)',
        scales: { x: { time: false, range: stripRange } },
        axes: [{ ...AXIS }, { ...AXIS }],
        series: [{ label: 't' }, ...ANGLE_SERIES.map(([, label, stroke]) => ({ label, stroke, width: 1.5 }))],
        legend: { show: false },
      },
      this.angleStrip.data(),
      box(),
    );
    this.muscle = new uPlot(
      {
        ...size,
        title: 'Selected muscle',
        scales: { x: { time: false, range: stripRange }, u: { range: [0, 1.6] }, N: {} },
        axes: [{ ...AXIS }, { ...AXIS, scale: 'u' }, { ...AXIS, scale: 'N', side: 1, grid: { show: false } }],
        series: [
          { label: 't' },
          { label: 'activation', stroke: '#6fd06f', scale: 'u', width: 1.5 },
          { label: 'L/Lopt', stroke: '#4fb3e8', scale: 'u', width: 1.5 },
          { label: 'force (N)', stroke: '#e06c75', scale: 'N', width: 1.5 },
        ],
        legend: { show: false },
      },
      this.muscleStrip.data(),
      box(),
    );
    const point = { stroke: '#ffd54a', width: 0, points: { show: true, size: 9, fill: '#ffd54a' } };
    this.length = new uPlot(
      {
        ...size,
        title: 'Force-length (F/Fmax vs L/Lopt)',
        scales: { x: { time: false, range: [...LENGTH_RANGE] }, y: { range: [0, 1.6] } },
        axes: [{ ...AXIS }, { ...AXIS }],
        series: [
          {},
          ...MODEL_SERIES.map(([, label, stroke]) => ({
            label: `a fL ${label}`,
            stroke,
            width: 1.5,
            spanGaps: true,
          })),
          { label: 'fPE', stroke: '#4fb3e8', width: 1, spanGaps: true },
          { label: 'total', stroke: '#c8ccd4', width: 1, dash: [4, 3], spanGaps: true },
          { label: 'now', ...point },
        ],
        legend: { show: true, live: false },
      },
      [[], [], [], [], [], [], []],
      box(),
    );
    this.velocity = new uPlot(
      {
        ...size,
        title: 'Force-velocity (fV vs v/vmax)',
        scales: { x: { time: false, range: [...VELOCITY_RANGE] }, y: { range: [0, 1.8] } },
        axes: [{ ...AXIS }, { ...AXIS }],
        series: [
          {},
          ...MODEL_SERIES.map(([, label, stroke]) => ({
            label: `fV ${label}`,
            stroke,
            width: 1.5,
            spanGaps: true,
          })),
          { label: 'now', ...point },
        ],
        legend: { show: true, live: false },
      },
      [[], [], [], [], []],
      box(),
    );
  }

  setCoordinates(names: readonly string[]): void {
    this.angleIndex = ANGLE_SERIES.map(([name]) => names.indexOf(name));
    this.angleStrip.clear();
  }

  /** The muscle whose strip and curves are shown (null: none), in the three models and which one runs. */
  selectMuscle(label: string | null, params: MuscleCurves | null): void {
    this.params = params;
    this.curveActivation = Number.NaN;
    this.lastFiber = null;
    this.fiberVelocity = 0;
    this.muscleStrip.clear();
    const title = this.muscle.root.querySelector('.u-title');
    if (title)
      title.textContent =
        label && params ? `${label} · ${MODEL_LABEL[params.current]}` : 'Selected muscle (click one)';
    this.muscle.root.dataset.muscleModel = params?.current ?? '';
    delete this.muscle.root.dataset.force;
    if (!params) {
      this.length.setData([[], [], [], [], [], [], []]);
      this.velocity.setData([[], [], [], [], []]);
    }
  }

  /** Adds a frame's values to the strips (time in s, coordinates in rad). */
  push(time: number, coordinates: Float64Array, muscle: MuscleSample | null): void {
    this.angleStrip.push(
      time,
      this.angleIndex.map((i) => (i < 0 ? Number.NaN : toDegrees(coordinates[i]!))),
    );
    if (!muscle || !this.params) return;
    // Fiber velocity from successive frames (the frames carry lengths, not velocities).
    if (this.lastFiber && time > this.lastFiber.time) {
      this.fiberVelocity = (muscle.fiberLength - this.lastFiber.length) / (time - this.lastFiber.time);
    } else if (this.lastFiber && time < this.lastFiber.time) {
      this.fiberVelocity = 0;
    }
    this.lastFiber = { time, length: muscle.fiberLength };
    // The selected muscle's force now (N), for tests: the strip's last value.
    this.muscle.root.dataset.force = String(muscle.force);
    this.muscleStrip.push(time, [
      muscle.activation,
      muscle.fiberLength / this.params.thelen.optimalFiberLength,
      muscle.force,
    ]);
    this.operating = operatingPoint(this.params, muscle.activation, muscle.fiberLength, this.fiberVelocity);
    this.operatingActivation = muscle.activation;
  }

  /**
   * Redraws the next chart in turn (one a call, so that a frame redraws at most one chart): called every
   * interval / 4, each chart is redrawn every interval.
   */
  drawNext(): void {
    this.drawChart(this.next);
    this.next = (this.next + 1) % CHARTS;
  }

  private drawChart(i: number): void {
    if (i === 0) {
      this.angles.setData(this.angleStrip.data());
      return;
    }
    if (!this.params) return;
    if (i === 1) {
      this.muscle.setData(this.muscleStrip.data());
      return;
    }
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

  dispose(): void {
    for (const p of [this.angles, this.muscle, this.length, this.velocity]) p.destroy();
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
