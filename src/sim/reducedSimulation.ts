import { type LimitForceSI, limitForce } from '../model/force/coordinateLimit.ts';
import { POSE_STRIDE, type Readout, VELOCITY_STRIDE, WRENCH_STRIDE } from '../model/kinematics/layout.ts';
import type { KinematicTree } from '../model/kinematics/tree.ts';
import { kinematicTree } from '../model/kinematics/tree.ts';
import { fromMat3Into } from '../model/math/quat.ts';
import { IDENTITY_TRANSFORM } from '../model/math/transform.ts';
import { compileLoops } from '../model/multibody/loops.ts';
import { startingCoordinates } from '../model/multibody/startingCoordinates.ts';
import { SingularMassError, TreeDynamics } from '../model/multibody/treeDynamics.ts';
import { fromModelBody } from '../model/ragdoll/massProps.ts';
import { MuscleGeometry } from '../model/ragdoll/muscleGeometry.ts';
import type { AnyModel, Model } from '../model/schema.ts';
import { limitForcesOf } from './modelInputs.ts';
import type { ModelPlant } from './modelPlant.ts';
import { DIVERGED_TURN_RATE, type ModelSimulationOptions, SimulationDiverged } from './modelSimulation.ts';
import { PlantBase, PlantForces } from './plantBase.ts';
import { DEFAULT_DT } from './simulation.ts';

/** 1/s per 1/dt: Baumgarte's rate of the constraints' drift as a share of the step rate (0.1: ten steps). */
const STABILIZATION = 0.1;

export class ReducedSimulation extends PlantBase implements ModelPlant {
  readonly coordinateNames: readonly string[];
  readonly bodyNames: readonly string[];
  readonly bodyParents: readonly number[];
  readonly tree: KinematicTree;
  readonly dt: number;
  readonly ground = null;
  private readonly dynamics: TreeDynamics;
  private readonly q: Float64Array;
  private readonly u: Float64Array;
  private readonly geometry: MuscleGeometry;
  private readonly actuators: readonly { readonly coordinate: number; readonly optimalForce: number }[];
  /** The force elements on the bodies (springs, bushings, body actuators, PrescribedForces, path forces). */
  private readonly elements: PlantForces;
  private readonly limitForces: readonly { readonly coordinate: number; readonly law: LimitForceSI }[];
  /** Per generalized coordinate: its clamped range (infinite where it is not clamped or limits are off). */
  private readonly lo: Float64Array;
  private readonly hi: Float64Array;
  private readonly pathQ: Float64Array;
  private readonly clampLo: Float64Array;
  private readonly clampHi: Float64Array;
  private readonly poses: Float64Array;
  private readonly velocities: Float64Array;
  private readonly wrenches: Float64Array;
  private readonly coordinateForces: Float64Array;
  private readonly rates: Float64Array;
  private readonly tau: Float64Array;
  private readonly stage: Float64Array[];
  private readonly forced: Float64Array;
  /** The state at the step's start (kept where a step fails). */
  private readonly before: Float64Array;
  private readonly beforeSpeeds: Float64Array;
  /** Whether poses and velocities are those of the current state. */
  private fresh = false;

  constructor(model: AnyModel, options: ModelSimulationOptions = {}) {
    super(model, options);
    if (options.ground) throw new Error('the ground and its contact boxes need the Rapier construction');
    const contact =
      (model.contactForces?.length ?? 0) +
      (model.smoothContacts?.length ?? 0) +
      (model.elasticForces?.length ?? 0);
    if (contact > 0) throw new Error('contact forces need the Rapier construction');
    this.dt = options.dt ?? DEFAULT_DT;
    const tree = kinematicTree(model);
    this.tree = tree;
    const nc = tree.coordinates.length;
    this.coordinateNames = tree.coordinates;
    this.bodyNames = tree.bodies.slice(1);
    this.bodyParents = Array.from(tree.parentOfBody.slice(1), (p) => p - 1);
    const { held, initial } = startingCoordinates(model, tree, {
      hold: options.hold,
      initial: options.initialPose,
    });
    const free = Array.from({ length: nc }, (_, c) => c).filter((c) => !held[c] && !tree.dependent[c]);
    const loops = compileLoops(tree, model.bodyConstraints ?? []);
    const masses = model.bodies.map((b) => fromModelBody(b));
    // Bodies in tree order are the model's in file order (kinematicTree).
    this.dynamics = new TreeDynamics(
      tree,
      masses,
      free,
      initial,
      model.gravity,
      loops,
      STABILIZATION / this.dt,
    );
    const n = free.length;
    this.q = Float64Array.from(free, (c) => initial[c]!);
    this.u = new Float64Array(n);
    for (const [name, speed] of Object.entries(options.initialSpeeds ?? {})) {
      const c = tree.coordinateIndex.get(name);
      if (c === undefined) throw new Error(`initial speeds: unknown coordinate ${name}`);
      if (!Number.isFinite(speed))
        throw new Error(`initial speeds: ${name} must be a finite number, got ${speed}`);
      const k = free.indexOf(c);
      if (k >= 0) this.u[k] = speed;
    }
    const limited = options.limitClamped ?? true;
    this.lo = Float64Array.from(free, (c) =>
      limited && model.coordinates[c]!.clamped ? model.coordinates[c]!.range[0] : Number.NEGATIVE_INFINITY,
    );
    this.hi = Float64Array.from(free, (c) =>
      limited && model.coordinates[c]!.clamped ? model.coordinates[c]!.range[1] : Number.POSITIVE_INFINITY,
    );
    this.clampLo = Float64Array.from(model.coordinates, (c) =>
      limited && c.clamped ? c.range[0] : Number.NEGATIVE_INFINITY,
    );
    this.clampHi = Float64Array.from(model.coordinates, (c) =>
      limited && c.clamped ? c.range[1] : Number.POSITIVE_INFINITY,
    );
    const nb = this.bodyNames.length;
    this.poses = new Float64Array(POSE_STRIDE * nb);
    this.velocities = new Float64Array(VELOCITY_STRIDE * nb);
    this.wrenches = new Float64Array(WRENCH_STRIDE * nb);
    this.coordinateForces = new Float64Array(nc);
    this.rates = new Float64Array(nc);
    this.pathQ = new Float64Array(nc);
    this.tau = new Float64Array(n);
    this.stage = Array.from({ length: 9 }, () => new Float64Array(n));
    this.forced = new Float64Array(n);
    this.before = new Float64Array(n);
    this.beforeSpeeds = new Float64Array(n);
    const mounted = {
      bodies: this.bodyNames.map((name, b) => ({
        parent: this.bodyParents[b]!,
        modelBodies: [{ name, offset: IDENTITY_TRANSFORM }],
      })),
      joints: tree.joints.map((j) => ({ child: tree.bodyIndex.get(j.child)! - 1 })),
    };
    this.geometry = new MuscleGeometry(model as Model, mounted, { warmStart: options.warmStart ?? true });
    const actuators = model.actuators ?? [];
    this.actuators = actuators.map((a) => {
      const coordinate = tree.coordinateIndex.get(a.coordinate);
      if (coordinate === undefined)
        throw new Error(`CoordinateActuator ${a.name}: unknown coordinate ${a.coordinate}`);
      const joint = tree.joints.find((j) => j.coordinates.includes(coordinate))!;
      // The speeds here are the coordinates' rates; a Ball's or Free's rotation speed is its angular velocity.
      if (joint.angularVelocitySpeeds && joint.coordinates.indexOf(coordinate) < 3)
        throw new Error(
          `CoordinateActuator ${a.name} on the rotation of ${joint.name} needs the Rapier construction`,
        );
      return { coordinate, optimalForce: a.optimalForce };
    });
    this.limitForces = limitForcesOf(model, tree, held);
    // Every body's velocity is the tree's here: any force may read it.
    const bodyIndex = (force: string) => (body: string) => {
      if (body === 'ground') return -1;
      const i = tree.bodyIndex.get(body);
      if (i === undefined) throw new Error(`${force}: unknown body ${body}`);
      return i - 1;
    };
    this.elements = new PlantForces(model, bodyIndex, mounted, options.warmStart ?? true);
    for (const [name, value] of Object.entries(options.excitations ?? {})) this.setExcitation(name, value);
    this.refresh();
    // A singular mass matrix (bodies of no mass) is refused here, naming the coordinate, not at the first step.
    this.dynamics.accelerations(this.q, this.u, this.tau, this.stage[2]!);
    this.geometry.updateLengths(this.poses, this.pathQ);
    this.muscles?.equilibrate(this.geometry.lengths);
    this.elements.startPaths(this.poses, this.pathQ);
  }

  /** Poses, Jacobian, body poses and velocities and the paths' coordinates at the current state. */
  private refresh(): void {
    if (this.fresh) return;
    const d = this.dynamics;
    d.pose(this.q);
    d.jacobian();
    const nb = this.bodyNames.length;
    const poses = d.poses.bodies;
    for (let b = 0; b < nb; b++) {
      const X = poses[b + 1]!;
      const o = POSE_STRIDE * b;
      this.poses[o] = X.translation.x;
      this.poses[o + 1] = X.translation.y;
      this.poses[o + 2] = X.translation.z;
      fromMat3Into(X.rotation, 0, this.poses, o + 3);
    }
    const v = this.velocities;
    v.fill(0);
    const J = d.J;
    for (let k = 0; k < d.n; k++) {
      const uk = this.u[k]!;
      if (uk === 0) continue;
      for (let b = 0; b < nb; b++) {
        const i = (k * nb + b) * 6;
        const o = VELOCITY_STRIDE * b;
        v[o] = v[o]! + J[i + 3]! * uk;
        v[o + 1] = v[o + 1]! + J[i + 4]! * uk;
        v[o + 2] = v[o + 2]! + J[i + 5]! * uk;
        v[o + 3] = v[o + 3]! + J[i]! * uk;
        v[o + 4] = v[o + 4]! + J[i + 1]! * uk;
        v[o + 5] = v[o + 5]! + J[i + 2]! * uk;
      }
    }
    d.coordinateRates(this.u, this.rates);
    for (let c = 0; c < this.pathQ.length; c++)
      this.pathQ[c] = Math.min(this.clampHi[c]!, Math.max(this.clampLo[c]!, d.q[c]!));
    this.fresh = true;
  }

  protected override stepOnce(): void {
    this.refresh();
    this.checkDiverged();
    const w = this.wrenches;
    const f = this.coordinateForces;
    w.fill(0);
    f.fill(0);
    const q = this.dynamics.q;
    if (this.muscles !== null) {
      this.geometry.updateLengths(this.poses, this.pathQ);
      this.muscles.step(this.geometry.lengths, this.dt);
      this.geometry.applyTensions(this.muscles.tensions, this.poses, w, f);
    }
    this.actuators.forEach((a, k) => {
      f[a.coordinate] = f[a.coordinate]! + a.optimalForce * this.controls[k]!;
    });
    for (const { coordinate, law } of this.limitForces)
      f[coordinate] = f[coordinate]! + limitForce(law, q[coordinate]!, this.rates[coordinate]!);
    this.elements.addWrenches(
      this.time,
      this.controls,
      this.actuators.length,
      this.poses,
      this.velocities,
      w,
    );
    this.elements
      .updateTensions(this.poses, this.pathQ, this.dt)
      ?.applyTensions(this.elements.pathTensions, this.poses, w, f);
    this.tau.fill(0);
    this.dynamics.addGeneralizedForces(w, f, this.tau);
    try {
      this.integrate();
    } catch (e) {
      // A mass matrix turned singular within a step is a state left behind (not finite, or at a pose where the
      // coordinates lose a degree of freedom); the state before the step stays.
      if (!(e instanceof SingularMassError)) throw e;
      this.q.set(this.before);
      this.u.set(this.beforeSpeeds);
      throw new SimulationDiverged(
        `the simulation diverged at t = ${this.time.toFixed(3)} s: within the step ${e.message.replace(/; .*/, '')}`,
      );
    }
    this.stepCount++;
    this.fresh = false;
  }

  /** One classical Runge-Kutta step of (q, u) under the held generalized forces, then the clamped ranges held. */
  private integrate(): void {
    const { dynamics: d, q, u, tau, dt } = this;
    this.before.set(q);
    this.beforeSpeeds.set(u);
    const n = d.n;
    const [qs, us, a1, a2, a3, a4, u2, u3, u4] = this.stage as [
      Float64Array,
      Float64Array,
      Float64Array,
      Float64Array,
      Float64Array,
      Float64Array,
      Float64Array,
      Float64Array,
      Float64Array,
    ];
    // The step's start is posed already (refresh, in stepOnce).
    d.accelerations(q, u, tau, a1, true);
    // The held forces' own accelerations at q, for their symplectic share below.
    const forced = this.forced;
    d.forcedAccelerations(tau, forced);
    for (let k = 0; k < n; k++) {
      qs[k] = q[k]! + 0.5 * dt * u[k]!;
      us[k] = u[k]! + 0.5 * dt * a1[k]!;
    }
    u2.set(us);
    d.accelerations(qs, us, tau, a2);
    for (let k = 0; k < n; k++) {
      qs[k] = q[k]! + 0.5 * dt * u2[k]!;
      us[k] = u[k]! + 0.5 * dt * a2[k]!;
    }
    u3.set(us);
    d.accelerations(qs, us, tau, a3);
    for (let k = 0; k < n; k++) {
      qs[k] = q[k]! + dt * u3[k]!;
      us[k] = u[k]! + dt * a3[k]!;
    }
    u4.set(us);
    d.accelerations(qs, us, tau, a4);
    for (let k = 0; k < n; k++) {
      // Runge-Kutta's positions take a force held through the step at half its symplectic Euler share (dt^2 / 2
      // against dt^2): on a muscle's stiffness alone that grows an oscillation by (w dt)^2 / 4 a step (the rod
      // four-bar's Thelen muscles diverged within 14 ms). The other half makes the held forces' part symplectic
      // Euler, as the engine steps them; gravity and the inertial forces stay Runge-Kutta's.
      q[k] = q[k]! + (dt / 6) * (u[k]! + 2 * u2[k]! + 2 * u3[k]! + u4[k]!) + 0.5 * dt * dt * forced[k]!;
      u[k] = u[k]! + (dt / 6) * (a1[k]! + 2 * a2[k]! + 2 * a3[k]! + a4[k]!);
    }
    // A clamped coordinate stops at its range's bound: put back on it, and where it moves on out the speeds
    // projected onto those that hold it there and keep the loops (TreeDynamics.stop).
    const stops: number[] = [];
    for (let k = 0; k < n; k++) {
      if (q[k]! < this.lo[k]!) {
        q[k] = this.lo[k]!;
        if (u[k]! < 0) stops.push(k);
      } else if (q[k]! > this.hi[k]!) {
        q[k] = this.hi[k]!;
        if (u[k]! > 0) stops.push(k);
      }
    }
    if (stops.length > 0) d.stop(q, u, stops);
  }

  /** SimulationDiverged where a coordinate or speed is not finite or a body turns faster than any body's motion. */
  private checkDiverged(): void {
    const v = this.velocities;
    const limit = DIVERGED_TURN_RATE * DIVERGED_TURN_RATE;
    for (let k = 0; k < this.q.length; k++) {
      if (!Number.isFinite(this.q[k]!) || !Number.isFinite(this.u[k]!)) {
        throw new SimulationDiverged(
          `the simulation diverged at t = ${this.time.toFixed(3)} s: ${this.coordinateNames[this.dynamics.free[k]!]} is not finite`,
        );
      }
    }
    for (let b = 0; b < this.bodyNames.length; b++) {
      const o = VELOCITY_STRIDE * b;
      const w2 = v[o + 3]! * v[o + 3]! + v[o + 4]! * v[o + 4]! + v[o + 5]! * v[o + 5]!;
      if (!(w2 <= limit)) {
        throw new SimulationDiverged(
          `the simulation diverged at t = ${this.time.toFixed(3)} s: body ${this.bodyNames[b]} turns at ` +
            `${Math.sqrt(w2).toFixed(0)} rad/s`,
        );
      }
    }
  }

  coordinates<T extends Readout = Float64Array>(out?: T): T {
    const target = out ?? (new Float64Array(this.coordinateNames.length) as T);
    this.refresh();
    target.set(this.dynamics.q);
    return target;
  }

  bodyTransforms<T extends Readout = Float64Array>(out?: T): T {
    const target = out ?? (new Float64Array(POSE_STRIDE * this.bodyNames.length) as T);
    this.refresh();
    target.set(this.poses);
    return target;
  }

  bodyVelocities<T extends Readout = Float64Array>(out?: T): T {
    const target = out ?? (new Float64Array(VELOCITY_STRIDE * this.bodyNames.length) as T);
    this.refresh();
    target.set(this.velocities);
    return target;
  }

  lowestContactPoint(): number {
    return Number.NaN;
  }

  /** Nothing to release (no engine). */
  free(): void {}
}
