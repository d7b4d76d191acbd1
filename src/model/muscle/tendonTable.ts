// The tendon force of every muscle with its fiber held, for the physics steps between a muscle's fiber steps:
// its constants in flat arrays (no per-muscle object loads in the per-step loop), the tendon curve is curves.ts's
// tendonStrainForce and the MTU-range test thelen.ts isForceless's, so the same bits.
import { tendonStrainForce } from './curves.ts';
import type { MuscleParams } from './params.ts';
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
      tensions[m] = this.maxForce[m]! * tendonStrainForce(this.eToe[m]!, this.kLin[m]!, this.toeScale[m]!, x);
    }
  }
}
