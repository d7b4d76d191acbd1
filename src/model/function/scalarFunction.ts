// The one-argument functions OpenSim evaluates for joint transforms and moving path points.

export interface ScalarFunction {
  value(x: number): number;
  /** First derivative d value / d x. */
  derivative(x: number): number;
}
