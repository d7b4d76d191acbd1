// The ragdoll's contacts with the ground as flat arrays: where each contact point is, its normal, and the force
// the ground put on the body through it over the last step. Filled by the physics (Simulation.contacts) and
// read by controllers (the standing controller's support polygon and centre of pressure).

export class ContactSet {
  /** Contacts filled by the last read (<= capacity). */
  count = 0;
  /** Per contact: the ragdoll body (spec order) touching the ground. */
  readonly body: Int32Array;
  /** Per contact: the point in ground (3), m. */
  readonly point: Float64Array;
  /** Per contact: the unit normal (3) from the ground into the body. */
  readonly normal: Float64Array;
  /** Per contact: the normal force on the body (N, >= 0): the last step's normal impulse over its duration. */
  readonly normalForce: Float64Array;

  constructor(readonly capacity: number) {
    this.body = new Int32Array(capacity);
    this.point = new Float64Array(3 * capacity);
    this.normal = new Float64Array(3 * capacity);
    this.normalForce = new Float64Array(capacity);
  }

  /** The sum of the normal forces, N. */
  totalNormalForce(): number {
    let sum = 0;
    for (let i = 0; i < this.count; i++) sum += this.normalForce[i]!;
    return sum;
  }

  /**
   * The centre of pressure: the normal-force-weighted mean of the contact points (3, into out), or NaN where no
   * contact bears a force.
   */
  centreOfPressure(out: Float64Array): Float64Array {
    let sum = 0;
    let x = 0;
    let y = 0;
    let z = 0;
    for (let i = 0; i < this.count; i++) {
      const f = this.normalForce[i]!;
      sum += f;
      x += f * this.point[3 * i]!;
      y += f * this.point[3 * i + 1]!;
      z += f * this.point[3 * i + 2]!;
    }
    out[0] = sum > 0 ? x / sum : Number.NaN;
    out[1] = sum > 0 ? y / sum : Number.NaN;
    out[2] = sum > 0 ? z / sum : Number.NaN;
    return out;
  }
}
