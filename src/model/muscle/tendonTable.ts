// The tendon force of every muscle with its fiber held, for the physics steps between a muscle's fiber steps:
// its constants in flat arrays (no per-muscle object loads in the per-step loop), the arithmetic exactly that
// of curves.ts tendonForceLength and thelen.ts isForceless, so the same bits.
import { exp } from '../math/libm.ts';
import { type MuscleParams, TENDON_F_TOE, TENDON_K_TOE } from './params.ts';
import { MTU_MAX_RATIO, MTU_MIN_RATIO, type MuscleRules } from './rules.ts';

export class TendonTable {
  private readonly maxForce: Float64Array;
  private readonly slack: Float64Array;
  private readonly eToe: Float64Array;
  private readonly kLin: Float64Array;
  private readonly toeScale: Float64Array;
  /** MTU lengths outside [lo, hi] carry no force (the section 4.1 MTU-range rule; unbounded when it is off). */
  private readonly lo: Float64Array;
  private readonly hi: Float64Array;

  constructor(params: readonly MuscleParams[], rules: MuscleRules) {
    this.maxForce = Float64Array.from(params, (p) => p.maxIsometricForce);
    this.slack = Float64Array.from(params, (p) => p.tendonSlackLength);
    this.eToe = Float64Array.from(params, (p) => p.eToe);
    this.kLin = Float64Array.from(params, (p) => p.kLin);
    this.toeScale = Float64Array.from(params, (p) => p.toeScale);
    this.lo = Float64Array.from(params, (p) =>
      rules.mtuRange ? MTU_MIN_RATIO * p.restMtuLength : Number.NEGATIVE_INFINITY,
    );
    this.hi = Float64Array.from(params, (p) =>
      rules.mtuRange ? MTU_MAX_RATIO * p.restMtuLength : Number.POSITIVE_INFINITY,
    );
  }

  /**
   * tensions[m] = tendon force (N) at MTU length lengths[m] with the fiber's length along the tendon
   * along[m] (L_CE cos(phi)), for every muscle m except those with (m - skipFirst) a multiple of skipEvery.
   */
  held(
    lengths: Float64Array,
    along: Float64Array,
    tensions: Float64Array,
    skipFirst: number,
    skipEvery: number,
  ): void {
    const n = tensions.length;
    let phase = (((0 - skipFirst) % skipEvery) + skipEvery) % skipEvery;
    for (let m = 0; m < n; m++) {
      const skip = phase === 0;
      phase = phase + 1 === skipEvery ? 0 : phase + 1;
      if (skip) continue;
      const length = lengths[m]!;
      if (length < this.lo[m]! || length > this.hi[m]!) {
        tensions[m] = 0;
        continue;
      }
      const x = (length - along[m]!) / this.slack[m]! - 1;
      const eToe = this.eToe[m]!;
      let f = 0;
      if (x > eToe) f = this.kLin[m]! * (x - eToe) + TENDON_F_TOE;
      else if (x > 0) f = this.toeScale[m]! * (exp((TENDON_K_TOE * x) / eToe) - 1);
      tensions[m] = this.maxForce[m]! * f;
    }
  }
}
