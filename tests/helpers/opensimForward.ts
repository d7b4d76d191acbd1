// A model simulated against an OpenSim forward run of the same file, every coordinate sampled every 0.01 s (the
// force and contact generators' `forward` runs, OpenSim's Runge-Kutta-Merson at accuracy 1e-9).
import type { AnyModel } from '../../src/model/schema.ts';
import { ModelSimulation, type ModelSimulationOptions } from '../../src/sim/modelSimulation.ts';

/** One OpenSim run: its start (coordinates, and speeds or locks where the generator set them) and its samples. */
export interface ForwardRun {
  initial: Record<string, number>;
  speeds?: Record<string, number>;
  locked?: string[];
  columns: string[];
  rows: number[][];
}

/** The worst coordinate error over the run (rad, m; NaN once any is) and where; `late` the worst over its last `tail` s. */
export interface ForwardErrors {
  worst: number;
  at: string;
  late: number;
}

/**
 * Simulates the model from the run's start with these options, stepping to each sample, and measures the errors;
 * `each` sees the simulation at every sample after the first (k: the row's index), before it is freed.
 */
export async function forwardErrors(
  model: AnyModel,
  run: Pick<ForwardRun, 'columns' | 'rows'>,
  options: ModelSimulationOptions,
  tail = 0,
  each?: (sim: ModelSimulation, k: number) => void,
): Promise<ForwardErrors> {
  const sim = await ModelSimulation.create(model, options);
  const index = run.columns.slice(1).map((n) => sim.coordinateNames.indexOf(n));
  // The fixture's sampling interval (0.01 s in most).
  const steps = Math.round((run.rows[1]![0]! - run.rows[0]![0]!) / sim.dt);
  const end = run.rows.at(-1)![0]!;
  let worst = 0;
  let at = '';
  let late = 0;
  for (let k = 1; k < run.rows.length; k++) {
    const row = run.rows[k]!;
    sim.step(steps);
    const q = sim.coordinates();
    index.forEach((i, k) => {
      const e = Math.abs(q[i]! - row[k + 1]!);
      // A NaN stays the worst, so a run that breaks down fails.
      if (e > worst || Number.isNaN(e)) {
        worst = e;
        at = `${run.columns[k + 1]} at ${row[0]!.toFixed(2)} s`;
      }
      if (row[0]! > end - tail - 1e-9) late = Math.max(late, e);
    });
    each?.(sim, k);
  }
  sim.free();
  return { worst, at, late };
}
