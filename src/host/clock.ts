// The worker's stepping clock: how many fixed physics steps are due for the wall time that passed, so
// simulated time follows wall time (times a speed factor). A catch-up limit caps the steps per tick; time
// beyond it is dropped (the simulation falls behind rather than freezing the worker to catch up).
// Wall time only decides how many steps to run, never what a step computes.

export interface ClockStats {
  /** Wall seconds counted while running. */
  readonly wall: number;
  /** Simulated seconds the clock asked for. */
  readonly simulated: number;
  /** Simulated seconds dropped by the catch-up limit. */
  readonly dropped: number;
}

export class StepClock {
  private last: number | null = null;
  /** Simulated seconds owed but not yet stepped (always < dt after a tick under the limit). */
  private owed = 0;
  private wall = 0;
  private simulated = 0;
  private dropped = 0;

  /**
   * @param dt the physics step (s)
   * @param maxCatchUp most simulated seconds one tick may run (s)
   */
  constructor(
    readonly dt: number,
    readonly maxCatchUp: number,
  ) {
    if (!(dt > 0) || !(maxCatchUp >= dt)) throw new Error('StepClock: need dt > 0 and maxCatchUp >= dt');
  }

  /** Most steps one tick runs. */
  get maxSteps(): number {
    return Math.floor(this.maxCatchUp / this.dt + 1e-9);
  }

  /** Steps due at wall time `now` (s, any monotonic origin) at `speed` simulated seconds per wall second. */
  due(now: number, speed: number): number {
    if (this.last === null || now < this.last) {
      this.last = now;
      return 0;
    }
    const elapsed = now - this.last;
    this.last = now;
    this.wall += elapsed;
    this.owed += elapsed * speed;
    // The small tolerance keeps a tick of exactly k dt (in floating point) from running k - 1 steps.
    let steps = Math.floor(this.owed / this.dt + 1e-9);
    const max = this.maxSteps;
    if (steps > max) {
      this.dropped += this.owed - max * this.dt;
      steps = max;
      this.owed = 0;
    } else {
      this.owed = Math.max(0, this.owed - steps * this.dt);
    }
    this.simulated += steps * this.dt;
    return steps;
  }

  /** Forget the last tick (on pause, or after a long synchronous rebuild): the gap is not owed. */
  hold(): void {
    this.last = null;
    this.owed = 0;
  }

  stats(): ClockStats {
    return { wall: this.wall, simulated: this.simulated, dropped: this.dropped };
  }
}
