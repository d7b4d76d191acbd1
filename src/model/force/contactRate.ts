// How fast a model's contact forces act on its bodies, for the explicit steps that apply them: per engine body, the
// sum of its contacts' normal stiffness k (N/m, the force law's slope in depth) and damping c (N s/m: the
// Hunt-Crossley term's slope in normal speed and friction's in slip speed at small slip, the law's steepest), and
// over the bodies the rate max(sqrt(k / m), c / m) (1/s; m the body's engine mass). A step h applying those forces
// explicitly follows them while rate * h stays below about 2 (a spring of frequency w for w h < 2, a damper for
// c h / m < 2); beyond, each step overshoots more than the last. Measured on Moco's running model
// (subject_20dof18musc_running) from its default pose, its feet deep in the ground: friction's slope 4 f per m/s
// (0.8 / 0.2 m/s) on thousands of newtons.
/** Sums a step's contacts per body and gives their fastest rate. */
export class ContactRates {
  private readonly stiffness: Float64Array;
  private readonly damping: Float64Array;

  /** `masses`: each engine body's mass (kg), by the body index the contact forces apply their wrenches to. */
  constructor(private readonly masses: Float64Array) {
    this.stiffness = new Float64Array(masses.length);
    this.damping = new Float64Array(masses.length);
  }

  reset(): void {
    this.stiffness.fill(0);
    this.damping.fill(0);
  }

  /** One contact between two bodies (-1: ground, which nothing moves), its stiffness k and damping c. */
  note(body1: number, body2: number, k: number, c: number): void {
    if (body1 >= 0) {
      this.stiffness[body1] = this.stiffness[body1]! + k;
      this.damping[body1] = this.damping[body1]! + c;
    }
    if (body2 >= 0) {
      this.stiffness[body2] = this.stiffness[body2]! + k;
      this.damping[body2] = this.damping[body2]! + c;
    }
  }

  /** 1/s: the fastest body's max(sqrt(k / m), c / m) (0 with no contact). */
  get rate(): number {
    let r = 0;
    for (let b = 0; b < this.masses.length; b++) {
      const m = this.masses[b]!;
      if (!(m > 0)) continue;
      r = Math.max(r, Math.sqrt(this.stiffness[b]! / m), this.damping[b]! / m);
    }
    return r;
  }
}
