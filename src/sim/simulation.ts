// The muscle-driven ragdoll: one object that Node (tests, CLI, benchmarks) and the browser's Web Worker both
// drive. No DOM, no three.js, no wall clock: only a clock the caller passes (the bench) times the step.

import { POSE_STRIDE, type Readout, VELOCITY_STRIDE, WRENCH_STRIDE } from '../model/kinematics/layout.ts';
import { kinematicTree } from '../model/kinematics/tree.ts';
import { hypot3 } from '../model/math/libm.ts';
import { rotateInto } from '../model/math/quat.ts';
import type { MuscleModel } from '../model/muscle/model.ts';
import { MuscleSet } from '../model/muscle/muscleSet.ts';
import type { MuscleParams } from '../model/muscle/params.ts';
import type { MuscleRules } from '../model/muscle/rules.ts';
import { type Preset, presetRules, presetValues } from '../model/preset.ts';
import type { ContactSet } from '../model/ragdoll/contacts.ts';
import { JointState } from '../model/ragdoll/jointState.ts';
import { JointTorques } from '../model/ragdoll/jointTorques.ts';
import { kneeAnchors, splineChildOrigin } from '../model/ragdoll/knee.ts';
import { MuscleGeometry } from '../model/ragdoll/muscleGeometry.ts';
import { buildRagdollSpec, posesAt, type RagdollSpec, ragdollCoordinates } from '../model/ragdoll/spec.ts';
import { splitStance, standingPose } from '../model/ragdoll/standing.ts';
import type { Model } from '../model/schema.ts';
import { BodyIO } from './bodyIO.ts';
import { stateHash } from './hash.ts';
import { loadRapier, type Rapier } from './rapier.ts';
import { buildWorld, type PelvisMode, type RagdollWorld, setJointAnchors } from './world.ts';

// Step settings, chosen from measurements (scripts/bench-timestep.ts: worst last-0.5 s error against the six
// OpenSim patterns, fastest body in a settled all-muscles-on run, worst joint separation falling freely with
// every muscle on, CPU time; and the fast-check robustness runs of tests/system, 40 a mode with a fixed seed):
// - The OpenSim error hardly depends on the step: 2.6-2.8 deg worst (the seed experiment's hip, where our knee
//   sits on its +10 deg limit and OpenSim's does not) for 1, 2 and 3 ms, 3.5-3.9 deg at 4 ms.
// - The muscles couple to the bodies explicitly through their tendons (the stiff element): a settled body stays
//   still (< 0.03 m/s with 8 PGS iterations) up to 3 ms. 2 ms leaves that margin and keeps the step a whole
//   fraction of the 0.01 s the OpenSim reference and the CLI sample at.
// - Rapier's joints under kilonewton muscle forces, with a light arm or foot hitting the ground: one solver
//   substep (any number of PGS iterations) blew a joint apart (30 mm to 1.5 m) in about 1 free-fall run in 20;
//   two substeps of 4 PGS iterations did not in 90 runs (worst separation 1.6 mm). (Measured on the old box
//   ground, whose contact manifolds were part of that: world.ts.)
// - Free mode, deep robustness runs (ROBUSTNESS_RUNS=100 with fc.sample's seeds 92, 7, 2024, 11, 12345): on the
//   half-space ground two substeps still let the torso landing on an arm lying flat (elbow on its 0 deg limit)
//   pull the shoulder 5.6 and 6.4 mm apart (2 runs in 500); three held all 500 (worst 3.2 mm separation,
//   2.9 deg past a limit, 7.2 m/s). The fixed mode has no landings and passed its deep runs with two (300 runs,
//   seeds 2392, 7, 2024: 0.18 mm, 1.0 deg, 3.7 m/s), so it keeps them. Cost (bench setup, median CPU time per step,
//   interleaved in one process, three runs at load 5-8): fixed 2 x 4 144-174 us, free 2 x 4 159-215 us, free
//   3 x 4 190-246 us (Rapier's part: 94-129, 115-154, 160-193 us).
// - The fibers (the costliest muscle work) take turns: each advances every DEFAULT_FIBER_INTERVAL steps with
//   the model core's implicit step, which is stable at any length; the tendons follow the MTU every step. The
//   OpenSim error is the same at 1, 2 and 4 (2.8, 2.7, 2.6 deg).

/** Physics time step, s. */
export const DEFAULT_DT = 0.002;
/** Implicit fiber sub-steps per fiber step. */
export const DEFAULT_MUSCLE_SUBSTEPS = 1;
/** Physics steps per fiber step (muscles.ts: the fibers take turns, the tendons follow every step). */
export const DEFAULT_FIBER_INTERVAL = 4;
/** Rapier solver iterations (substeps) per step with the pelvis fixed, and PGS iterations in each. */
export const DEFAULT_SOLVER_ITERATIONS = 2;
export const DEFAULT_PGS_ITERATIONS = 4;
/** Rapier solver iterations (substeps) per step in the free mode, where bodies land on the ground. */
export const FREE_SOLVER_ITERATIONS = 3;
/**
 * PGS iterations in each substep on subtalar feet (SimulationOptions.subtalar), whose 0.1 kg talus between two
 * hinges Rapier's impulse joints do not resolve in 4: one step's accelerations against RagdollDynamics were 66
 * rad/s^2 off (of 570) at 3 x 4, 21.9 at 2 x 16, 8.9 at 3 x 16, 3.4 at 3 x 32 (tests/control/ragdollDynamics.test.ts). More
 * substeps instead (12 x 4: 3.3) let the soles creep on the ground (quiet standing on them fell at 6.5 s).
 */
export const SUBTALAR_PGS_ITERATIONS = 16;
/**
 * Rapier solver iterations (substeps) per step on subtalar feet with the pelvis free, of SUBTALAR_PGS_ITERATIONS
 * each. The PGS iterations are what the talus needs, not the substeps: under the whole-body QP 2 x 16 held all
 * 14 single-leg cases of `bench-stance.ts --subtalar true --only mid` as 3 x 16 did, at 0.79 of the step's cost
 * (`bench --stand true --feet subtalar`: 207 against 262 us), where 3 x 12 (226 us) held 2. The quasi-static
 * stance held 5 of them on 2 x 16 and needs 3 (balance.ts solverIterationsFor).
 */
export const SUBTALAR_SOLVER_ITERATIONS = 2;

export interface SimulationOptions {
  /**
   * 'seed' (86 kg, g 9.81, Table 1 muscles, section 4.1 rules; the default) or 'opensim' (the model's own
   * values, OpenSim's muscle rules).
   */
  readonly preset?: Preset;
  /** 'fixed': pelvis held in the air (default); 'free': on a ground plane. */
  readonly pelvis?: PelvisMode;
  /** Hold the lumbar joint at 0 (the OpenSim reference runs lock it). Default false. */
  readonly lockLumbar?: boolean;
  /**
   * Feet on gait2392's ankle and subtalar joints (the talus a body of its own between two hinges: spec.ts
   * SpecOptions.subtalar); subtalar_angle_r/l then are ragdoll coordinates the muscles drive, and the pose
   * controller can stand on one leg (stance.ts). Rapier then takes SUBTALAR_PGS_ITERATIONS (and, the pelvis
   * free, SUBTALAR_SOLVER_ITERATIONS). Default false.
   */
  readonly subtalar?: boolean;
  /**
   * Initial values of model coordinates by name (rad, m); the model's defaults for the rest, except that with
   * the pelvis free the body starts standing (src/model/ragdoll/standing.ts: leaned over its feet) unless the
   * pose sets pelvis_tilt or an ankle.
   */
  readonly initialPose?: Readonly<Record<string, number>>;
  /**
   * With the pelvis free, the right foot starts this far ahead of the left (m, heel to heel along x; negative: the
   * left ahead; within MAX_STRIDE): src/model/ragdoll/standing.ts splitStance, over the given pose. Default 0
   * (side by side, standingPose).
   */
  readonly stride?: number;
  /** Apply muscle forces to the bodies (default true; false leaves a passive ragdoll, for diagnostics). */
  readonly muscleForces?: boolean;
  /** Initial excitations by muscle name (others 0); activations start equal to them, fibers at equilibrium. */
  readonly excitations?: Readonly<Record<string, number>>;
  readonly dt?: number;
  readonly muscleSubsteps?: number;
  readonly fiberInterval?: number;
  /**
   * Default: DEFAULT_SOLVER_ITERATIONS (fixed), FREE_SOLVER_ITERATIONS (free), SUBTALAR_SOLVER_ITERATIONS (free
   * on subtalar feet).
   */
  readonly solverIterations?: number;
  readonly pgsIterations?: number;
  /**
   * Muscle rules (default: the preset's, presets.ts presetRules: the seed report's section 4.1 rules for 'seed',
   * none of them for 'opensim', i.e. OpenSim's Thelen2003Muscle as OpenSim runs it).
   */
  readonly rules?: MuscleRules;
  /** First-order activation dynamics (default true); false makes activation follow excitation at once. */
  readonly activationDynamics?: boolean;
  /**
   * The muscles to run, by class and properties, in model.muscles' order: the muscle model (Thelen, Millard or
   * De Groote; src/model/muscle/choice.ts musclesFor). Default: model.muscles, Thelen2003Muscle under the preset
   * and `rules`; Millard and De Groote muscles run as OpenSim 4.6 runs them whatever the preset.
   */
  readonly muscles?: readonly import('../model/schema.ts').AnyMuscle[];
  /**
   * A clock (ms) to time the step's two halves with, into `timings` (the bench passes performance.now). None by
   * default: this code then reads no clock (Rapier's WASM reads one for its profiling counters only).
   */
  readonly clock?: () => number;
}

/** Time spent in the two halves of the step since the last resetTimings(), by options.clock (the bench). */
export interface StepTimings {
  steps: number;
  physicsSeconds: number;
  /** Of physicsSeconds, the time in Rapier's own step (the rest: body I/O, joint torques, pushes, anchors). */
  rapierSeconds: number;
  muscleSeconds: number;
}

const PELVIS_COORDINATE_COUNT = 6;
/** m: knee anchor moves smaller than this are not sent to Rapier. */
const ANCHOR_TOLERANCE = 1e-5;

export class Simulation {
  readonly muscleNames: readonly string[];
  readonly coordinateNames: readonly string[];
  readonly bodyNames: readonly string[];
  readonly dt: number;
  /** The muscle rules this simulation runs (options.rules, or its preset's). */
  readonly rules: MuscleRules;
  readonly spec: RagdollSpec;
  /** The preset this simulation was created with. */
  readonly preset: Preset;
  /** Gravity's magnitude, m/s^2 (along the model's -y). */
  readonly gravity: number;
  /** Every muscle's parameters in the preset (muscleNames order), as the Thelen muscle step uses them. */
  readonly muscleParams: readonly MuscleParams[];
  /** The Millard or De Groote muscles that run instead (muscleNames order), or null for Thelen's. */
  readonly muscleModels: readonly MuscleModel[] | null;
  /** How the pelvis is held: 'fixed' in the air, or 'free' on the ground. */
  readonly pelvis: PelvisMode;
  readonly timings: StepTimings = { steps: 0, physicsSeconds: 0, rapierSeconds: 0, muscleSeconds: 0 };
  private rw: RagdollWorld;
  private io: BodyIO;
  private readonly joints: JointState;
  private readonly muscles: MuscleSet;
  /** The muscles' paths on the ragdoll: the step's lengths and wrenches, the readers' geometry. */
  private readonly geometry: MuscleGeometry;
  private readonly modelQ: Float64Array;
  /** Model coordinate rates for the paths' lengthening speeds (muscleGeometry). */
  private readonly modelRates: Float64Array;
  /** Per model coordinate: the generalized force of moving path points sliding in their bodies (N m). */
  private readonly generalizedForces: Float64Array;
  /** For each model coordinate: its index in the ragdoll's coordinates, or -1 (held at 0: subtalar, mtp). */
  private readonly modelQSource: Int32Array;
  private readonly wrenches: Float64Array;
  private readonly coordinateJoint: Int32Array;
  /** Per model coordinate: the range the paths see it in (a hinge's limits; unbounded otherwise). */
  private readonly pathClampLo: Float64Array;
  private readonly pathClampHi: Float64Array;
  private readonly movingCoordinates: readonly number[];
  private readonly muscleIndex: ReadonlyMap<string, number>;
  private readonly anchors = new Float64Array(6);
  /** Per joint: the knee anchors last given to Rapier (NaN: never). */
  private lastAnchors = new Float64Array(0);
  private readonly jointTorques: JointTorques;
  private stepCount = 0;
  /** io and joints hold the current state (no world step since the last read). */
  private fresh = false;
  /** io's linear velocities are those of the current state too (readLinear since the last read). */
  private linearFresh = false;
  private initialExcitations: Float64Array;
  /** The initial pose: options.initialPose, standing on the feet in the free mode. */
  private readonly initialPose: Readonly<Record<string, number>>;
  /** External pushes in progress: body index, force (N, ground), physics steps still to go. */
  private readonly pushes: { body: number; fx: number; fy: number; fz: number; steps: number }[] = [];

  static async create(model: Model, options: SimulationOptions = {}): Promise<Simulation> {
    return new Simulation(await loadRapier(), model, options);
  }

  private constructor(
    private readonly R: Rapier,
    private readonly model: Model,
    private readonly options: SimulationOptions,
  ) {
    const preset = options.preset ?? 'seed';
    const values = presetValues(model, preset);
    this.preset = preset;
    this.gravity = values.gravity;
    this.pelvis = options.pelvis ?? 'fixed';
    this.dt = options.dt ?? DEFAULT_DT;
    this.rules = options.rules ?? presetRules(preset);
    this.spec = buildRagdollSpec(model, { totalMass: values.totalMass, subtalar: options.subtalar ?? false });
    const given = options.initialPose ?? {};
    const leaned = ['pelvis_tilt', 'ankle_angle_r', 'ankle_angle_l'].some((c) => c in given);
    const stride = options.stride ?? 0;
    this.initialPose =
      this.pelvis === 'free' && stride !== 0
        ? { ...given, ...splitStance(model, this.spec, stride) }
        : this.pelvis === 'free' && !leaned
          ? standingPose(model, this.spec, undefined, given)
          : given;
    this.bodyNames = this.spec.bodies.map((b) => b.name);
    const coordinates = ragdollCoordinates(model, this.spec);
    const pelvisFixed = (options.pelvis ?? 'fixed') === 'fixed';
    this.joints = new JointState(
      this.spec,
      coordinates.slice(0, PELVIS_COORDINATE_COUNT),
      (j) => pelvisFixed && this.spec.joints[j]!.parent === 0,
    );
    this.coordinateNames = this.joints.coordinates;

    const tree = kinematicTree(model);
    this.geometry = new MuscleGeometry(model, this.spec);
    this.modelQ = new Float64Array(tree.coordinates.length);
    this.modelRates = new Float64Array(tree.coordinates.length);
    // OpenSim adds the moving points' generalized force too (GeometryPath::addInEquivalentForces: (dP/dq in
    // ground) . force, as a mobility force on the point's coordinate); without it the quadriceps lose their
    // moment arm from the moving insertion.
    this.generalizedForces = new Float64Array(tree.coordinates.length);
    this.modelQSource = Int32Array.from(tree.coordinates, (c) => this.coordinateNames.indexOf(c));
    this.wrenches = new Float64Array(WRENCH_STRIDE * this.spec.bodies.length);
    // Per model coordinate: (joint index << 2) | axis of the ragdoll joint that carries it, or -1.
    this.coordinateJoint = Int32Array.from(tree.coordinates, (c) => {
      const j = this.spec.joints.findIndex((s) => s.coordinates.includes(c));
      return j < 0 ? -1 : (j << 2) | this.spec.joints[j]!.coordinates.indexOf(c);
    });
    this.pathClampLo = new Float64Array(tree.coordinates.length).fill(Number.NEGATIVE_INFINITY);
    this.pathClampHi = new Float64Array(tree.coordinates.length).fill(Number.POSITIVE_INFINITY);
    tree.coordinates.forEach((_, i) => {
      const at = this.coordinateJoint[i]!;
      if (at < 0) return;
      const joint = this.spec.joints[at >> 2]!;
      if (joint.kind !== 'hinge') return;
      this.pathClampLo[i] = joint.ranges[at & 3]![0];
      this.pathClampHi[i] = joint.ranges[at & 3]![1];
    });
    this.movingCoordinates = [
      ...new Set(
        model.muscles.flatMap((m) =>
          m.path.flatMap((p) =>
            p.type === 'moving' ? [p.x.coordinate, p.y.coordinate, p.z.coordinate] : [],
          ),
        ),
      ),
    ].map((c) => {
      const i = tree.coordinates.indexOf(c);
      if (this.coordinateJoint[i]! < 0) throw new Error(`ragdoll: moving points follow ${c}, which it lacks`);
      return i;
    });

    this.jointTorques = new JointTorques(this.spec, this.dt, options.lockLumbar ?? false);
    this.muscles = new MuscleSet(model, {
      preset,
      rules: this.rules,
      activationDynamics: options.activationDynamics ?? true,
      substeps: options.muscleSubsteps ?? DEFAULT_MUSCLE_SUBSTEPS,
      fiberInterval: Math.max(1, Math.floor(options.fiberInterval ?? DEFAULT_FIBER_INTERVAL)),
      muscles: options.muscles,
    });
    this.muscleNames = this.muscles.names;
    // A Model's muscles are Thelen2003Muscles: MuscleSet has their parameters whatever class runs.
    this.muscleParams = this.muscles.params!;
    this.muscleModels = this.muscles.models;
    this.muscleIndex = new Map(this.muscleNames.map((n, i) => [n, i]));
    this.initialExcitations = new Float64Array(this.muscleNames.length);
    for (const [name, u] of Object.entries(options.excitations ?? {})) {
      this.initialExcitations[this.indexOfMuscle(name)] = clampExcitation(u);
    }

    const built = this.build(values.gravity);
    this.rw = built.rw;
    this.io = built.io;
    this.fresh = true;
  }

  private build(gravity: number): { rw: RagdollWorld; io: BodyIO } {
    const rw = buildWorld(this.R, this.spec, {
      mode: this.options.pelvis ?? 'fixed',
      gravity,
      dt: this.dt,
      lockLumbar: this.options.lockLumbar ?? false,
      solverIterations:
        this.options.solverIterations ??
        ((this.options.pelvis ?? 'fixed') === 'fixed'
          ? DEFAULT_SOLVER_ITERATIONS
          : this.options.subtalar
            ? SUBTALAR_SOLVER_ITERATIONS
            : FREE_SOLVER_ITERATIONS),
      pgsIterations:
        this.options.pgsIterations ??
        (this.options.subtalar ? SUBTALAR_PGS_ITERATIONS : DEFAULT_PGS_ITERATIONS),
      poses: posesAt(this.model, this.spec, this.initialPose),
    });
    this.lastAnchors = new Float64Array(6 * this.spec.joints.length).fill(Number.NaN);
    const io = new BodyIO(
      rw.world,
      rw.bodies,
      this.spec.bodies.map((b) => b.mass.com),
      rw.scratch,
    );
    io.read();
    this.linearFresh = false;
    this.joints.update(io.poses, io.velocities);
    this.muscles.excitations.set(this.initialExcitations);
    this.fillModelCoordinates(this.modelQ);
    this.geometry.updateLengths(io.poses, this.modelQ);
    this.muscles.equilibrate(this.geometry.lengths);
    return { rw, io };
  }

  private indexOfMuscle(name: string): number {
    const i = this.muscleIndex.get(name);
    if (i === undefined) throw new Error(`unknown muscle ${name}`);
    return i;
  }

  /** Reads the bodies and coordinates from Rapier once per step, however many getters ask. */
  private readState(): void {
    if (this.fresh) return;
    this.io.read();
    this.linearFresh = false;
    this.joints.update(this.io.poses, this.io.velocities);
    this.fresh = true;
  }

  /** readState and the linear velocities, read once per state however many getters ask. */
  private readLinearState(): void {
    this.readState();
    if (this.linearFresh) return;
    this.io.readLinear();
    this.linearFresh = true;
  }

  /** Simulated time, s. */
  get time(): number {
    return this.stepCount * this.dt;
  }

  get steps(): number {
    return this.stepCount;
  }

  /** Ground plane height in the free mode (NaN when the pelvis is fixed). */
  get groundHeight(): number {
    return this.rw.groundY;
  }

  setExcitation(name: string, value: number): void {
    this.muscles.excitations[this.indexOfMuscle(name)] = clampExcitation(value);
  }

  /**
   * Every muscle's excitation, in muscleNames order, clamped as setExcitation clamps them (the controller's
   * per-tick write: no name lookups).
   */
  setExcitationValues(values: ArrayLike<number>): void {
    const e = this.muscles.excitations;
    if (values.length !== e.length) {
      throw new Error(`setExcitationValues: ${values.length} values for ${e.length} muscles`);
    }
    for (let i = 0; i < e.length; i++) e[i] = clampExcitation(values[i]!);
  }

  /** Sets the named muscles' excitations; with `others`, every unnamed muscle gets that value. */
  setExcitations(values: Readonly<Record<string, number>>, others?: number): void {
    if (others !== undefined) this.muscles.excitations.fill(clampExcitation(others));
    for (const [name, u] of Object.entries(values)) this.setExcitation(name, u);
  }

  /** Excitations in muscleNames order (a live view; do not write). */
  get excitations(): Float64Array {
    return this.muscles.excitations;
  }

  step(n = 1): void {
    for (let i = 0; i < n; i++) this.stepOnce();
  }

  private stepOnce(): void {
    const clock = this.options.clock;
    const t0 = clock ? clock() : 0;
    const io = this.io;
    this.readState();
    const t1 = clock ? clock() : 0;
    this.fillModelCoordinates(this.modelQ);
    this.geometry.updateLengths(io.poses, this.modelQ);
    this.muscles.step(this.geometry.lengths, this.dt);
    const w = this.wrenches;
    w.fill(0);
    if (this.options.muscleForces ?? true) {
      this.geometry.applyTensions(this.muscles.tensions, io.poses, w, this.generalizedForces);
      this.addMovingPointTorques();
    }
    const t2 = clock ? clock() : 0;
    this.jointTorques.add(this.joints, this.io.poses, this.wrenches);
    if (this.pushes.length > 0) this.addPushes();
    this.moveKneeAnchors();
    io.applyWrenches(w, this.dt);
    const t3 = clock ? clock() : 0;
    this.rw.step();
    this.fresh = false;
    this.stepCount++;
    const t4 = clock ? clock() : 0;
    this.timings.steps++;
    this.timings.muscleSeconds += (t2 - t1) / 1000;
    this.timings.physicsSeconds += (t1 - t0 + (t4 - t2)) / 1000;
    this.timings.rapierSeconds += (t4 - t3) / 1000;
  }

  /**
   * Model coordinates for the muscle paths from the ragdoll's, 0 for those it lacks (subtalar, mtp). Hinge
   * angles are clamped to their ranges: Rapier's hard limits let an angle pass its bound by thousandths of a
   * degree, and a conditional path point whose range ends at that bound (gait2392's gastrocnemii at the knee's
   * 10 deg) would flicker on and off, its muscle's length jumping by millimetres from one step to the next.
   */
  private fillModelCoordinates(out: Float64Array): void {
    const q = this.joints.q;
    const lo = this.pathClampLo;
    const hi = this.pathClampHi;
    for (let i = 0; i < this.modelQ.length; i++) {
      const s = this.modelQSource[i]!;
      out[i] = s < 0 ? 0 : Math.min(hi[i]!, Math.max(lo[i]!, q[s]!));
    }
  }

  /** The pushes in progress, at their bodies' centres of mass; a push ends after its last step. */
  private addPushes(): void {
    const w = this.wrenches;
    const poses = this.io.poses;
    for (let i = this.pushes.length - 1; i >= 0; i--) {
      const p = this.pushes[i]!;
      const o = WRENCH_STRIDE * p.body;
      const k = POSE_STRIDE * p.body;
      // Torque about the body's origin of a force at its centre of mass: (com - origin) x F.
      const rx = this.io.coms[3 * p.body]! - poses[k]!;
      const ry = this.io.coms[3 * p.body + 1]! - poses[k + 1]!;
      const rz = this.io.coms[3 * p.body + 2]! - poses[k + 2]!;
      w[o] = w[o]! + p.fx;
      w[o + 1] = w[o + 1]! + p.fy;
      w[o + 2] = w[o + 2]! + p.fz;
      w[o + 3] = w[o + 3]! + (ry * p.fz - rz * p.fy);
      w[o + 4] = w[o + 4]! + (rz * p.fx - rx * p.fz);
      w[o + 5] = w[o + 5]! + (rx * p.fy - ry * p.fx);
      if (--p.steps <= 0) this.pushes.splice(i, 1);
    }
  }

  /**
   * Pushes a body: the force (N, in ground: x forward, y up, z to the body's right) acts at its centre of mass
   * from the next step on, for `duration` s (rounded to whole steps, at least one).
   */
  push(body: string, force: readonly [number, number, number], duration: number): void {
    const b = this.bodyNames.indexOf(body);
    if (b < 0) throw new Error(`push: unknown body ${body} (${this.bodyNames.join(', ')})`);
    if (!force.every(Number.isFinite) || force.length !== 3) {
      throw new Error(`push: the force must be three finite numbers (N), got ${JSON.stringify(force)}`);
    }
    if (!Number.isFinite(duration) || duration <= 0) {
      throw new Error(`push: the duration must be a positive number of seconds, got ${duration}`);
    }
    if (this.pelvis === 'fixed' && b === 0) {
      throw new Error('push: the pelvis is fixed');
    }
    const steps = Math.max(1, Math.round(duration / this.dt));
    this.pushes.push({ body: b, fx: force[0], fy: force[1], fz: force[2], steps });
  }

  /**
   * The whole body's centre of mass (x, y, z; m) and its velocity (vx, vy, vz; m/s) in ground, at the current
   * state (6 values).
   */
  centreOfMass<T extends Readout = Float64Array>(out?: T): T {
    const target = out ?? (new Float64Array(6) as T);
    this.readLinearState();
    const poses = this.io.poses;
    const v = this.io.velocities;
    const coms = this.io.coms;
    let m = 0;
    let x = 0;
    let y = 0;
    let z = 0;
    let vx = 0;
    let vy = 0;
    let vz = 0;
    for (let b = 0; b < this.spec.bodies.length; b++) {
      const mb = this.spec.bodies[b]!.mass.mass;
      const k = POSE_STRIDE * b;
      const w = VELOCITY_STRIDE * b;
      const rx = coms[3 * b]! - poses[k]!;
      const ry = coms[3 * b + 1]! - poses[k + 1]!;
      const rz = coms[3 * b + 2]! - poses[k + 2]!;
      m += mb;
      x += mb * coms[3 * b]!;
      y += mb * coms[3 * b + 1]!;
      z += mb * coms[3 * b + 2]!;
      // v_com = v_origin + w x (com - origin)
      vx += mb * (v[w]! + v[w + 4]! * rz - v[w + 5]! * ry);
      vy += mb * (v[w + 1]! + v[w + 5]! * rx - v[w + 3]! * rz);
      vz += mb * (v[w + 2]! + v[w + 3]! * ry - v[w + 4]! * rx);
    }
    target[0] = x / m;
    target[1] = y / m;
    target[2] = z / m;
    target[3] = vx / m;
    target[4] = vy / m;
    target[5] = vz / m;
    return target;
  }

  /** Moving path points' generalized forces, on the joints that carry their coordinates. */
  private addMovingPointTorques(): void {
    const g = this.generalizedForces;
    for (const c of this.movingCoordinates) {
      const tau = g[c]!;
      if (tau === 0) continue;
      const at = this.coordinateJoint[c]!;
      const j = at >> 2;
      const axis = at & 3;
      this.joints.addJointTorque(
        j,
        axis === 0 ? tau : 0,
        axis === 1 ? tau : 0,
        axis === 2 ? tau : 0,
        this.io.poses,
        this.wrenches,
      );
    }
  }

  /** The knees' anchors go to the instantaneous centre of gait2392's knee motion at the current angle. */
  private moveKneeAnchors(): void {
    const specs = this.spec.joints;
    const a = this.anchors;
    for (let j = 0; j < specs.length; j++) {
      const s = specs[j]!;
      if (!s.translating) continue;
      kneeAnchors(s, this.joints.q[this.joints.offset(j)]!, a);
      // Each anchor update is a few WASM calls: skip moves below 10 micrometres (the knee barely turned).
      const last = this.lastAnchors;
      let moved = 0;
      for (let i = 0; i < 6; i++) moved = Math.max(moved, Math.abs(a[i]! - last[6 * j + i]!));
      if (moved < ANCHOR_TOLERANCE) continue;
      last.set(a, 6 * j);
      setJointAnchors(this.rw.world, this.rw.scratch, this.rw.joints[j]!.handle, a);
    }
  }

  /**
   * Per joint (spec order): the distance (m) between its two anchor points in ground, i.e. how far Rapier's
   * joint has come apart. The knees' anchors are the instantaneous-centre ones of the current angle.
   */
  jointSeparations<T extends Readout = Float64Array>(out?: T): T {
    const target = out ?? (new Float64Array(this.spec.joints.length) as T);
    this.readState();
    const poses = this.io.poses;
    const specs = this.spec.joints;
    const a = this.anchors;
    for (let j = 0; j < specs.length; j++) {
      const s = specs[j]!;
      if (s.translating) {
        kneeAnchors(s, this.joints.q[this.joints.offset(j)]!, a);
      } else {
        const f = s.parentFrame.translation;
        const m = s.childFrame.translation;
        a.set([f.x, f.y, f.z, m.x, m.y, m.z]);
      }
      const p1 = pointInGround(poses, s.parent, a[0]!, a[1]!, a[2]!);
      const p2 = pointInGround(poses, s.child, a[3]!, a[4]!, a[5]!);
      target[j] = hypot3(p1[0] - p2[0], p1[1] - p2[1], p1[2] - p2[2]);
    }
    return target;
  }

  /** Per knee (in spec joint order, knees only): distance (m) of the tibia origin from gait2392's splines. */
  kneeSplineErrors(): number[] {
    this.readState();
    const out: number[] = [];
    this.spec.joints.forEach((s, j) => {
      if (!s.translating) return;
      const p = splineChildOrigin(s, this.joints.q[this.joints.offset(j)]!);
      const want = pointInGround(this.io.poses, s.parent, p.x, p.y, p.z);
      const c = POSE_STRIDE * s.child;
      out.push(
        hypot3(this.io.poses[c]! - want[0], this.io.poses[c + 1]! - want[1], this.io.poses[c + 2]! - want[2]),
      );
    });
    return out;
  }

  /** Coordinates (rad, m for pelvis translations) in coordinateNames order, at the current state. */
  coordinates<T extends Readout = Float64Array>(out?: T): T {
    const target = out ?? (new Float64Array(this.coordinateNames.length) as T);
    this.readState();
    target.set(this.joints.q);
    return target;
  }

  /**
   * Coordinate rates (rad/s, m/s for pelvis translations) in coordinateNames order, at the current state: the
   * ones the step's joint torques use (a ball joint's from its X-Y-Z sequence, cos q2 kept >= 0.05).
   */
  coordinateSpeeds<T extends Readout = Float64Array>(out?: T): T {
    const target = out ?? (new Float64Array(this.coordinateNames.length) as T);
    this.readLinearState();
    target.set(this.joints.qdot);
    // The pelvis translations' rates are its origin's velocity, which readState leaves to readLinear.
    target[3] = this.io.velocities[0]!;
    target[4] = this.io.velocities[1]!;
    target[5] = this.io.velocities[2]!;
    return target;
  }

  coordinate(name: string): number {
    const i = this.coordinateNames.indexOf(name);
    if (i < 0) throw new Error(`unknown coordinate ${name}`);
    return this.coordinates()[i]!;
  }

  /** Body frame poses, POSE_STRIDE a body (px, py, pz, qx, qy, qz, qw), in bodyNames order, at the current state. */
  bodyTransforms<T extends Readout = Float64Array>(out?: T): T {
    const target = out ?? (new Float64Array(POSE_STRIDE * this.bodyNames.length) as T);
    this.readState();
    target.set(this.io.poses);
    return target;
  }

  /**
   * Velocities of the body frame origins and angular velocities (VELOCITY_STRIDE a body, in ground), in
   * bodyNames order, at the current state.
   */
  bodyVelocities<T extends Readout = Float64Array>(out?: T): T {
    const target = out ?? (new Float64Array(VELOCITY_STRIDE * this.bodyNames.length) as T);
    this.readLinearState();
    target.set(this.io.velocities);
    return target;
  }

  /** Activation per muscle (muscleNames order), after the last step. */
  activations<T extends Readout = Float64Array>(out?: T): T {
    return copyInto(this.muscles.activations, out);
  }

  /** Tendon force per muscle, N, after the last step. */
  forces<T extends Readout = Float64Array>(out?: T): T {
    return copyInto(this.muscles.tensions, out);
  }

  /** Fiber length per muscle, m, after the last step. */
  fiberLengths<T extends Readout = Float64Array>(out?: T): T {
    return copyInto(this.muscles.fiberLengths, out);
  }

  /**
   * The muscles' shared geometry brought to the current state: every path point placed, MTU lengths, lengthening
   * speeds and what moment arms need (src/model/ragdoll/muscleGeometry.ts), at the model coordinates the muscle
   * step gives the paths (hinge angles clamped to their ranges). The same object the step takes its lengths
   * from: read it before the next step.
   */
  muscleGeometry(): MuscleGeometry {
    this.readLinearState();
    this.fillModelCoordinates(this.modelQ);
    this.geometry.update(this.io.poses, this.modelQ);
    const rates = this.modelRates;
    const qdot = this.joints.qdot;
    for (let i = 0; i < rates.length; i++) {
      const s = this.modelQSource[i]!;
      rates[i] = s < 0 ? 0 : qdot[s]!;
    }
    this.geometry.updateSpeeds(this.io.poses, this.io.velocities, rates);
    return this.geometry;
  }

  /**
   * World path points of every muscle at the last step's pose: muscle m's active points are points
   * 3 * first[m] .. 3 * (first[m] + count[m]) - 1 (x, y, z each).
   */
  pathPoints<T extends Readout = Float32Array>(out?: T): { points: T; first: Int32Array; count: Int32Array } {
    const paths = this.geometry.paths;
    const points = copyInto(paths.points, out ?? (new Float32Array(paths.points.length) as T));
    return { points, first: paths.first, count: paths.count };
  }

  /**
   * The ragdoll's contacts with the ground at the current state (after the last step: Rapier's solver contacts
   * and their normal impulses over dt) into `out`, up to its capacity; returns how many there are in all (more
   * than out.count when it was too small). None with the pelvis fixed (no ground).
   */
  contacts(out: ContactSet): number {
    out.count = 0;
    const ground = this.rw.ground;
    if (ground === null) return 0;
    let total = 0;
    const inv = 1 / this.dt;
    const g = ground.translation();
    const r = ground.rotation();
    for (const { collider, body } of this.rw.colliders) {
      this.rw.world.contactPair(ground, collider, (manifold, flipped) => {
        // The manifold's normal points from its first collider into its second; the ground is the first unless
        // flipped. Points that neither touch nor bear a force are the narrow phase's look-ahead: left out.
        const n = manifold.normal();
        const sign = flipped ? -1 : 1;
        for (let i = 0; i < manifold.numContacts(); i++) {
          const impulse = manifold.contactImpulse(i);
          if (impulse <= 0 && manifold.contactDist(i) > 0) continue;
          total++;
          if (out.count >= out.capacity) continue;
          const p = flipped ? manifold.localContactPoint2(i) : manifold.localContactPoint1(i);
          if (p === null) continue;
          const k = out.count++;
          rotateInto(r.x, r.y, r.z, r.w, p.x, p.y, p.z, out.point, 3 * k);
          out.body[k] = body;
          out.point[3 * k] = out.point[3 * k]! + g.x;
          out.point[3 * k + 1] = out.point[3 * k + 1]! + g.y;
          out.point[3 * k + 2] = out.point[3 * k + 2]! + g.z;
          out.normal[3 * k] = sign * n.x;
          out.normal[3 * k + 1] = sign * n.y;
          out.normal[3 * k + 2] = sign * n.z;
          out.normalForce[k] = impulse * inv;
        }
      });
    }
    return total;
  }

  /**
   * The fibers to static equilibrium at the current state, activations equal to the excitations set now (as at
   * the start of a run): a controller that takes over at t = 0 starts from its own activations, not from a
   * body that first sags while its muscles activate.
   */
  equilibrateMuscles(): void {
    this.readState();
    this.fillModelCoordinates(this.modelQ);
    this.geometry.updateLengths(this.io.poses, this.modelQ);
    this.muscles.equilibrate(this.geometry.lengths);
  }

  /** Back to the initial pose, at rest, fibers at equilibrium for the excitations set now; time 0. */
  reset(): void {
    this.rw.free();
    this.pushes.length = 0;
    this.initialExcitations = Float64Array.from(this.muscles.excitations);
    const built = this.build(presetValues(this.model, this.options.preset ?? 'seed').gravity);
    this.rw = built.rw;
    this.io = built.io;
    this.fresh = true;
    this.stepCount = 0;
  }

  /** Hex digest of the full state: body poses and velocities, muscle activations and fiber lengths. */
  stateHash(): string {
    this.readState();
    this.io.readLinear();
    return stateHash([this.io.poses, this.io.velocities, this.muscles.stateValues()]);
  }

  resetTimings(): void {
    this.timings.steps = 0;
    this.timings.physicsSeconds = 0;
    this.timings.rapierSeconds = 0;
    this.timings.muscleSeconds = 0;
  }

  /** Releases the Rapier world (WASM memory). The simulation cannot be used afterwards. */
  free(): void {
    this.rw.free();
  }
}

/** A point given in body b's frame, in ground. */
function pointInGround(
  poses: Float64Array,
  b: number,
  x: number,
  y: number,
  z: number,
): [number, number, number] {
  const k = POSE_STRIDE * b;
  const qx = poses[k + 3]!;
  const qy = poses[k + 4]!;
  const qz = poses[k + 5]!;
  const qw = poses[k + 6]!;
  const tx = 2 * (qy * z - qz * y);
  const ty = 2 * (qz * x - qx * z);
  const tz = 2 * (qx * y - qy * x);
  return [
    poses[k]! + x + qw * tx + (qy * tz - qz * ty),
    poses[k + 1]! + y + qw * ty + (qz * tx - qx * tz),
    poses[k + 2]! + z + qw * tz + (qx * ty - qy * tx),
  ];
}

function clampExcitation(u: number): number {
  if (!Number.isFinite(u)) throw new Error(`excitation must be a finite number, got ${u}`);
  return Math.min(1, Math.max(0, u));
}

function copyInto<T extends Readout>(src: Float64Array, out?: T): T {
  const target = out ?? (new Float64Array(src.length) as T);
  target.set(src);
  return target;
}
