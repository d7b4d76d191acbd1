// What scripts/reference/body_forces.py wrote: tests/fixtures/opensim/body_forces.json (OpenSim's states, each
// force alone, and its forward runs) and its models in tests/fixtures/opensim/forces/ (prescribed_force.osim,
// body_actuators.osim); and a force's wrenches at a recorded state as generalized forces, as OpenSim's M udot
// gives them (one speed per coordinate: pins and a slider).
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { POSE_STRIDE, WRENCH_STRIDE } from '../../src/model/kinematics/layout.ts';
import { type KinematicTree, kinematicTree } from '../../src/model/kinematics/tree.ts';
import { parseOsim } from '../../src/model/osim/parse.ts';
import { JointForces } from '../../src/model/path/jointForces.ts';
import type { AnyModel } from '../../src/model/schema.ts';
import type { ForwardRun } from './opensimForward.ts';
import { type BodyAt, bodyStatesInto } from './opensimStates.ts';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));

/** One force alone at a state: its generalized forces by coordinate, and a PrescribedForce's record or an actuator's control and actuation. */
export interface ForceAlone {
  generalized: Record<string, number>;
  record?: Record<string, number>;
  control?: number;
  actuation?: number;
}

export interface BodyForcesState {
  t: number;
  q: Record<string, number>;
  bodies: Record<string, BodyAt>;
  forces: Record<string, ForceAlone>;
}

export function readBodyForcesFixture(): {
  states: Record<string, BodyForcesState[]>;
  forward: Record<string, ForwardRun & { controls?: Record<string, number> }>;
} {
  return JSON.parse(readFileSync(here('../fixtures/opensim/body_forces.json'), 'utf8'));
}

export function readBodyForcesXml(file: string): string {
  return readFileSync(here(`../fixtures/opensim/forces/${file}`), 'utf8');
}

export function readBodyForcesModel(file: string): AnyModel {
  return parseOsim(readBodyForcesXml(file), file);
}

/** A model's bodies in its tree's order (the pose arrays' order) and the wrenches -> generalized forces map. */
export class GeneralizedForcesAt {
  readonly tree: KinematicTree;
  readonly names: readonly string[];
  private readonly jf: JointForces;
  readonly poses: Float64Array;
  readonly wrenches: Float64Array;

  constructor(model: AnyModel) {
    this.tree = kinematicTree(model);
    this.names = this.tree.bodies.slice(1);
    this.jf = new JointForces(this.tree, new Uint8Array(this.tree.coordinates.length));
    this.poses = new Float64Array(POSE_STRIDE * this.names.length);
    this.wrenches = new Float64Array(WRENCH_STRIDE * this.names.length);
  }

  /** A body's index in the pose arrays (-1: the ground). */
  index = (body: string): number => (body === 'ground' ? -1 : this.names.indexOf(body));

  /** Poses the state's bodies and clears the wrenches. */
  at(state: BodyForcesState): void {
    bodyStatesInto(this.names, state.bodies, this.poses);
    this.wrenches.fill(0);
  }

  /**
   * The worst error of the wrenches' generalized forces against OpenSim's, relative to the largest of OpenSim's
   * (an all-zero one is matched only by zeros).
   */
  error(state: BodyForcesState, want: Record<string, number>): number {
    const q = Float64Array.from(this.tree.coordinates, (c) => state.q[c]!);
    const out = new Float64Array(this.tree.coordinates.length);
    this.jf.addGeneralizedForces(this.poses, q, this.wrenches, out);
    const scale = Math.max(1e-300, ...Object.values(want).map(Math.abs));
    let worst = 0;
    this.tree.coordinates.forEach((c, i) => {
      worst = Math.max(worst, Math.abs(out[i]! - want[c]!) / scale);
    });
    return worst;
  }
}
