// The run so far, sampled: every coordinate's value and speed and every muscle's activation, fiber length and
// tendon force at each sample the host takes, kept in chunks of CHUNK samples allocated as the run goes (a short
// run costs little) up to a cap, past which the oldest chunk goes. The worker samples every
// RECORDING_INTERVAL of simulated time; the CLI at its --sample-dt.
import type { Simulation } from '../sim/simulation.ts';
import type { Recording } from './protocol.ts';

/** What a recorder holds: a Recording without the run's config and interval, which the host knows. */
export type Recorded = Omit<Recording, 'config' | 'interval'>;

/** Samples per chunk (about 1.3 MB for the ragdoll). */
export const CHUNK = 500;

interface Chunk {
  readonly time: Float64Array<ArrayBuffer>;
  readonly values: Float64Array<ArrayBuffer>;
  readonly speeds: Float64Array<ArrayBuffer>;
  readonly activations: Float64Array<ArrayBuffer>;
  readonly fiberLengths: Float64Array<ArrayBuffer>;
  readonly forces: Float64Array<ArrayBuffer>;
  used: number;
}

export class Recorder {
  readonly coordinates: readonly string[];
  readonly muscles: readonly string[];
  private chunks: Chunk[] = [];
  private droppedSamples = 0;
  private readonly maxChunks: number;
  private readonly scratch: Scratch;

  constructor(
    sim: Simulation,
    /** Most samples kept (rounded up to whole chunks); the oldest chunk goes when a new one would pass it. */
    readonly capacity: number,
  ) {
    if (!(Number.isInteger(capacity) && capacity >= 1))
      throw new Error(`Recorder: capacity ${capacity} is not a whole number >= 1`);
    this.coordinates = sim.coordinateNames;
    this.muscles = sim.muscleNames;
    this.maxChunks = Math.ceil(capacity / CHUNK);
    const nq = this.coordinates.length;
    const nm = this.muscles.length;
    this.scratch = {
      q: new Float64Array(nq),
      qdot: new Float64Array(nq),
      activations: new Float64Array(nm),
      fiberLengths: new Float64Array(nm),
      forces: new Float64Array(nm),
    };
  }

  /** Samples held. */
  get count(): number {
    return this.chunks.reduce((n, c) => n + c.used, 0);
  }

  /** Samples dropped from the start to stay within the capacity. */
  get dropped(): number {
    return this.droppedSamples;
  }

  /** Time of the newest sample, or -Infinity when none. */
  get lastTime(): number {
    const c = this.chunks[this.chunks.length - 1];
    return c && c.used > 0 ? c.time[c.used - 1]! : Number.NEGATIVE_INFINITY;
  }

  /** Appends `sim`'s current state (a simulation of the same coordinates and muscles). */
  sample(sim: Simulation): void {
    let c = this.chunks[this.chunks.length - 1];
    if (!c || c.used === CHUNK) {
      if (this.chunks.length === this.maxChunks) this.droppedSamples += this.chunks.shift()!.used;
      c = this.allocate();
      this.chunks.push(c);
    }
    write(c, c.used, sim, this.scratch);
    c.used++;
  }

  clear(): void {
    this.chunks = [];
    this.droppedSamples = 0;
  }

  /**
   * Every sample held in fresh arrays (the caller may transfer them), and last `sim`'s current state when given
   * and later than the newest sample (the run so far ends now, not at the last sample).
   */
  snapshot(sim?: Simulation): Recorded {
    const nq = this.coordinates.length;
    const nm = this.muscles.length;
    const now = sim !== undefined && sim.time > this.lastTime;
    const n = this.count + (now ? 1 : 0);
    const out: Chunk = {
      time: new Float64Array(n),
      values: new Float64Array(n * nq),
      speeds: new Float64Array(n * nq),
      activations: new Float64Array(n * nm),
      fiberLengths: new Float64Array(n * nm),
      forces: new Float64Array(n * nm),
      used: 0,
    };
    for (const c of this.chunks) {
      const k = out.used;
      out.time.set(c.time.subarray(0, c.used), k);
      out.values.set(c.values.subarray(0, c.used * nq), k * nq);
      out.speeds.set(c.speeds.subarray(0, c.used * nq), k * nq);
      out.activations.set(c.activations.subarray(0, c.used * nm), k * nm);
      out.fiberLengths.set(c.fiberLengths.subarray(0, c.used * nm), k * nm);
      out.forces.set(c.forces.subarray(0, c.used * nm), k * nm);
      out.used += c.used;
    }
    if (now) write(out, out.used, sim, this.scratch);
    return {
      dropped: this.droppedSamples,
      coordinates: this.coordinates,
      muscles: this.muscles,
      count: n,
      time: out.time,
      values: out.values,
      speeds: out.speeds,
      activations: out.activations,
      fiberLengths: out.fiberLengths,
      forces: out.forces,
    };
  }

  private allocate(): Chunk {
    const nq = this.coordinates.length;
    const nm = this.muscles.length;
    return {
      time: new Float64Array(CHUNK),
      values: new Float64Array(CHUNK * nq),
      speeds: new Float64Array(CHUNK * nq),
      activations: new Float64Array(CHUNK * nm),
      fiberLengths: new Float64Array(CHUNK * nm),
      forces: new Float64Array(CHUNK * nm),
      used: 0,
    };
  }
}

/** Scratch for one sample (the simulation's readers fill whole arrays; views would allocate each sample). */
interface Scratch {
  readonly q: Float64Array;
  readonly qdot: Float64Array;
  readonly activations: Float64Array;
  readonly fiberLengths: Float64Array;
  readonly forces: Float64Array;
}

/** Writes `sim`'s state as sample `k` of `c`. */
function write(c: Chunk, k: number, sim: Simulation, s: Scratch): void {
  const nq = s.q.length;
  const nm = s.forces.length;
  c.time[k] = sim.time;
  c.values.set(sim.coordinates(s.q), k * nq);
  c.speeds.set(sim.coordinateSpeeds(s.qdot), k * nq);
  c.activations.set(sim.activations(s.activations), k * nm);
  c.fiberLengths.set(sim.fiberLengths(s.fiberLengths), k * nm);
  c.forces.set(sim.forces(s.forces), k * nm);
}
