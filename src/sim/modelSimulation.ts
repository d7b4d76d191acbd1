// Any OpenSim model simulated body for body (beside the gait2392 ragdoll of simulation.ts): every model body a
// Rapier body with the model's own mass properties, every joint as src/model/multibody/description.ts makes
// it, the muscles of the model (the same MuscleSet and MuscleGeometry as the ragdoll's, each model body mounted
// on its own engine body; each muscle its own class: Thelen2003Muscle, Millard2012EquilibriumMuscle,
// DeGrooteFregly2016Muscle or Schutte1993Muscle_Deprecated, as OpenSim 4.6 runs them), the model's gravity, OpenSim's muscle rules (the
// opensim preset's). Coordinates
// are read back from the body poses every step (multibody/coordinates.ts). A floating root is held (`hold`) or
// left free, then on the ground when asked (`ground`: contact boxes from the bodies' mass properties,
// modelGround.ts).
// A muscle that wraps (PathWrapSet) is wrapped in the compiled paths (src/model/path/wrapPass.ts: OpenSim's
// wrapped length), and its tension acts as OpenSim's unit-tension point forces times the tension (tangent points
// included, on their wrap objects' bodies; GeometryPath::produceForces) on the engine bodies, as a straight
// muscle's does: the moment arm the body feels is OpenSim's computeMomentArm (not -dL/dq, where the two differ
// across an engaged wrap).
// A CoordinateCouplerConstraint's follower (description.ts) is a kinematic body posed from its coordinates each
// step (poseFollowers); what acts on it is carried to its parent and, through the coupler, to the independent
// coordinate (carryFollowers), as OpenSim's constraint carries it for a body without inertia of its own.
// A CoordinateLimitForce adds its spring and damper past its coordinate's limits (src/model/force/coordinateLimit.ts)
// as a generalized force along the coordinate's speed, as OpenSim applies it (consumeGeneralizedForce), the speed
// taken as the coordinate's change over the last step.
// A HuntCrossleyForce adds its contact forces between its ContactSpheres and ContactHalfSpaces
// (src/model/force/huntCrossley.ts, Simbody's law) at the bodies' poses and velocities read back each step, and a
// SmoothSphereHalfSpaceForce its sphere's on its half-space (src/model/force/smoothSphereHalfSpace.ts) the same way,
// and an ElasticFoundationForce its meshes' springs on the half-spaces and spheres they touch
// (src/model/force/elasticFoundation.ts; the meshes given as options.contactMeshes).
// A PointToPointSpring and a BushingForce add their forces on their two bodies (src/model/force/pointToPointSpring.ts,
// bushing.ts: Simbody's TwoPointLinearSpring and LinearBushing) at the bodies' poses and velocities read back each
// step. A Ligament or PathSpring (a path force) is a path like a muscle's (its points and wraps compiled the same
// way, in a MuscleGeometry of its own) with its tension law (src/model/force/pathForce.ts); its tension acts as
// the generalized forces of its unit-tension point forces, as a wrapped muscle's (its lengthening speed the path's
// change over the last step).
// A CoordinateActuator adds optimalForce * control as a generalized force on its coordinate (along its speed,
// as OpenSim applies it: CoordinateActuator::computeForce -> applyGeneralizedForce); its control is set by name
// like a muscle's excitation, held within its control bounds. A body actuator (PointActuator, PointToPointActuator,
// PistonActuator, TorqueActuator: src/model/force/bodyActuator.ts) adds optimalForce * control on its bodies at the poses read
// back, its control set by name the same way; a PrescribedForce (src/model/force/prescribedForce.ts) its
// functions of time at the step's start time.

import type RAPIER from '@dimforge/rapier3d-compat';
import { ContactRates } from '../model/force/contactRate.ts';
import { type LimitForceSI, limitForce } from '../model/force/coordinateLimit.ts';
import { ElasticFoundationForces, elasticSets } from '../model/force/elasticFoundation.ts';
import { ContactForces, contactSets } from '../model/force/huntCrossley.ts';
import {
  addSmoothContactWrenches,
  type SmoothContact,
  smoothContacts,
} from '../model/force/smoothSphereHalfSpace.ts';
import { bodyVelocities } from '../model/kinematics/jacobian.ts';
import { jointRatesInto, jointTransformInto } from '../model/kinematics/joint.ts';
import { POSE_STRIDE, type Readout, VELOCITY_STRIDE, WRENCH_STRIDE } from '../model/kinematics/layout.ts';
import type { KinematicTree } from '../model/kinematics/tree.ts';
import * as m3 from '../model/math/mat3.ts';
import { fromMat3, fromMat3Into, quatToMatrix } from '../model/math/quat.ts';
import {
  compose,
  IDENTITY_TRANSFORM,
  inverse,
  type Transform,
  transformPoint,
} from '../model/math/transform.ts';
import type { ContactTriangleMesh } from '../model/mesh/contactMesh.ts';
import { MultibodyCoordinates, offsetInGround } from '../model/multibody/coordinates.ts';
import {
  carried,
  describeMultibody,
  distanceFrames,
  type MultibodyDescription,
  movingAnchors,
  SCREW_FRAME1,
  SCREW_FRAME2,
  SCREW_RATE,
  SCREW_SIZE,
  screwFramesInto,
  screwLimits,
  universalFrames,
} from '../model/multibody/description.ts';
import { JointForces } from '../model/path/jointForces.ts';
import { combine, expressIn, type MassProps } from '../model/ragdoll/massProps.ts';
import { MuscleGeometry } from '../model/ragdoll/muscleGeometry.ts';
import type { AnyModel, AnyMuscle, Model } from '../model/schema.ts';
import { BodyIO, type CarriedBody } from './bodyIO.ts';
import { addModelGround, type ModelGround, type ModelGroundOptions, weldHost } from './modelGround.ts';
import { limitForcesOf } from './modelInputs.ts';
import { ModelLimits } from './modelLimits.ts';
import type { ModelPlant } from './modelPlant.ts';
import { buildMultibodyWorld, type MultibodyWorld, setFrame, setFrameFrom } from './multibodyWorld.ts';
import { MuscleDamping } from './muscleDamping.ts';
import { PlantBase, PlantForces } from './plantBase.ts';
import { loadRapier, type Rapier } from './rapier.ts';
import { DEFAULT_DT, DEFAULT_PGS_ITERATIONS } from './simulation.ts';
import { setJointAnchors } from './world.ts';

// Step settings measured against OpenSim's fixtures (tests/opensim/forwardModels.test.ts: worst last-0.5 s
// error of gait2354's hamstrings and iliopsoas-soleus cases, pelvis locked), with the muscles' wrenches held
// through the step as forces (bodyIO.ts holdWrenches): fibers every step and 4 solver substeps 3.50 and 0.85
// deg (hip rotation R, a slow swing OpenSim's hip makes too; 8 substeps 3.54 and 0.86, 2 substeps 1.63 and
// 0.83 but 2.5 times the worst trajectory error). With impulses instead of held forces the 2 s trajectories
// were twice as far from OpenSim's (worst 15.6 against 7.6 deg); fibers every 4th step (the ragdoll's
// DEFAULT_FIBER_INTERVAL) put the hamstrings case 7.31 deg off, every 2nd 2.95 (both with impulses).
/** Solver substeps per step. */
export const MODEL_SOLVER_ITERATIONS = 4;
// A model with a mass floor (a massless moving body: description.ts floorMasses) has a light engine body between
// heavier ones, which the solver's substeps converge on slowly. Measured against OpenSim (tests/opensim/
// massless.test.ts, worst coordinate error over 2 s, floor 1e-3): a massless cart under a pendulum 0.32 rad at 4
// substeps, 0.038 at 16, 0.034 at 32; a gimbal of two pins 5.0e-3, 3.5e-4, 3.1e-4.
/** Solver substeps per step where a body has a mass floor. */
export const MODEL_FLOOR_SOLVER_ITERATIONS = 16;
/** Physics steps per fiber step. */
export const MODEL_FIBER_INTERVAL = 1;
// With HuntCrossleyForces (stiff: the dynamic walker's 1e6 N/m^2 spheres on 0.1 kg shanks) the contact forces
// are evaluated before each of several engine steps a step, each of one solver substep. Measured against
// OpenSim's forward dynamics (tests/opensim/contact.test.ts, the walker dropped onto its platform, worst
// coordinate error over 2 s): 8 engine steps of 4 solver substeps 0.27 rad, 8 of 1 0.22, 16 of 1 0.034, 16 of 2
// 0.026, 32 of 1 0.017 (the error in the collapse at 1.6 s; over the last 0.2 s 2.0e-3, 1.8e-3 at 32); the same
// force once a 2 ms step shook the walker apart at its first touch (knee 1.3 rad off within 10 ms).
/** Engine steps a step where a model has contact forces (at the least: contactSubstepsFor). */
export const MODEL_CONTACT_SUBSTEPS = 16;
// Applied explicitly, the contact forces must not change faster than the engine steps follow: each step the
// engine steps are at least as many as keep the contacts' fastest rate (ContactRates: max(sqrt(k/m), c/m) of
// any body) times an engine step within CONTACT_RATE_STEP. Moco's running model from its default pose (its feet
// deep in the ground: friction's slope of thousands of N s/m on a 1 kg foot) diverged within a step at 16, 32 and
// 48 engine steps and ran at 64, its pelvis within 6e-3 rad of OpenSim's over 20 ms; by the rule it takes 1024 at
// first, 116 after 0.1 s and 16 by 0.5 s. The dynamic walker on its platform (tests/opensim/contact.test.ts) takes up
// to 41 in its impacts, and its worst coordinate error fell from 0.038 to 0.021 rad (at 2 times the rate: 0.029);
// every other contact case never goes past 16 (the same doubles).
/** The largest rate * engine step the contact forces are applied with. */
export const CONTACT_RATE_STEP = 1;
/** Engine steps a step at the most (a 2 ms step of 1024 costs about 1024 empty engine steps, 50 ms). */
export const MAX_CONTACT_SUBSTEPS = 1024;
/** Solver substeps of each of those engine steps. */
export const MODEL_CONTACT_SOLVER_ITERATIONS = 1;
/** m: moving-anchor changes smaller than this are not sent to Rapier (as the ragdoll's knees). */
const ANCHOR_TOLERANCE = 1e-6;
/**
 * rad/s: a body turning faster has diverged (no musculoskeletal motion comes near: a pitcher's shoulder turns at
 * about 150 rad/s). Measured: Moco's 2D_gait from its file's default pose, its feet 0.9 m into the floor, turns
 * its pelvis at 6300 rad/s after one step, and after the next the engine leaves every body at rest.
 */
export const DIVERGED_TURN_RATE = 1000;

/** The simulation has left what its fixed step can follow (a body's state not finite, or turning beyond DIVERGED_TURN_RATE). */
/**
 * Engine steps for a step of dt with contacts of this rate (1/s): at least `least`, as many as keep rate times an
 * engine step within CONTACT_RATE_STEP, at most MAX_CONTACT_SUBSTEPS.
 */
export function contactSubstepsFor(rate: number, dt: number, least: number): number {
  const wanted = Math.ceil((rate * dt) / CONTACT_RATE_STEP);
  return Math.min(
    MAX_CONTACT_SUBSTEPS,
    Math.max(least, Number.isFinite(wanted) ? wanted : MAX_CONTACT_SUBSTEPS),
  );
}

export class SimulationDiverged extends Error {
  override name = 'SimulationDiverged';
}

export interface ModelSimulationOptions {
  /** Coordinates held at their initial values besides those the file locks (e.g. the root's). */
  readonly hold?: readonly string[];
  /** Initial coordinate values by name (rad, m); the model's defaults for the rest. */
  readonly initialPose?: Readonly<Record<string, number>>;
  /**
   * Initial speeds by coordinate name (rad/s, m/s; OpenSim's generalized speeds), others 0; a held or dependent
   * coordinate's is 0. The model's default_speed_values are not applied: the Python dynamic walker's default
   * state (its right foot 6.6 cm into its platform at 2 m/s, 17 kN on a 0.1 kg shank) flies apart on these
   * steps (README, "Other OpenSim models"), where its default pose at rest does not.
   */
  readonly initialSpeeds?: Readonly<Record<string, number>>;
  /**
   * Initial excitations by muscle name (others 0; activations start equal to them, fibers at equilibrium) and
   * controls by CoordinateActuator or body actuator name (others 0).
   */
  readonly excitations?: Readonly<Record<string, number>>;
  /** The muscles to run in model.muscles' order (e.g. musclesFor's): default the model's own, of any class. */
  readonly muscles?: readonly AnyMuscle[];
  readonly dt?: number;
  readonly solverIterations?: number;
  readonly pgsIterations?: number;
  readonly fiberInterval?: number;
  /**
   * Warm-start the wrap cylinders' tangency refinement from the step before (default true; wrappedPath.ts
   * warmStart): along a run the tangent points stay within OpenSim's 0.1 deg of tangency but are not its
   * doubles (measured on subject_walk_scaled's 42 wrapped paths: over 200 steps of a run, scripts/bench-wrap.ts
   * --run, lengths within 7.5e-6 m of OpenSim's cold start and unit forces within 2.8e-3; over a walk-like swing,
   * wrappedPath.warmStart.test.ts, 1.1e-4 m and 3.5e-3), for about a third of the wrapping's cost.
   */
  readonly warmStart?: boolean;
  /** Limit clamped coordinates to their ranges (default true; OpenSim's forward dynamics does not: description.ts). */
  readonly limitClamped?: boolean;
  /**
   * With HuntCrossleyForces: engine steps a step, the contact forces evaluated before each (default
   * MODEL_CONTACT_SUBSTEPS); the other forces stay the step's.
   */
  readonly contactSubsteps?: number;
  /**
   * The ContactMeshes' triangle meshes by geometry name (src/model/mesh/contactMesh.ts: the CLI reads their files
   * beside the model, the worker those the page sent); an ElasticFoundationForce's mesh missing here is an error
   * naming it and its file.
   */
  readonly contactMeshes?: ReadonlyMap<string, ContactTriangleMesh>;
  /**
   * Take the rigid tendons' force-velocity damping implicitly over the step as joint motors (default true;
   * muscleDamping.ts); false applies every muscle's tension explicitly, as before.
   */
  readonly implicitDamping?: boolean;
  /** Contact boxes on the bodies and a ground half-space under them (modelGround.ts); none when absent. */
  readonly ground?: ModelGroundOptions;
}

export class ModelSimulation extends PlantBase implements ModelPlant {
  /** Every model coordinate, in the model's order. */
  readonly coordinateNames: readonly string[];
  readonly bodyNames: readonly string[];
  /** Per body: its parent's index in bodyNames (-1: ground). */
  readonly bodyParents: readonly number[];
  readonly tree: KinematicTree;
  readonly dt: number;
  readonly description: MultibodyDescription;
  private readonly rw: MultibodyWorld;
  private readonly io: BodyIO;
  private readonly reader: MultibodyCoordinates;
  private readonly geometry: MuscleGeometry;
  private readonly pathQ: Float64Array;
  private readonly clampLo: Float64Array;
  private readonly clampHi: Float64Array;
  private readonly wrenches: Float64Array;
  private readonly generalizedForces: Float64Array;
  /** Coordinates moving path points follow (tree indices), with the tree joint that carries each. */
  private readonly moving: readonly { readonly coordinate: number }[];
  /** The generalized forces' joint wrenches and the wrapped muscles' generalized forces (jointForces.ts). */
  private readonly jointForces: JointForces;
  /** The step's generalized forces per coordinate, per unit rate and per unit speed (applyGeneralizedForces). */
  private readonly byRate: Float64Array;
  private readonly bySpeed: Float64Array;
  private readonly movingJoints: readonly number[];
  /** Universal joints (engine indices): their frames follow their angles (reframe). */
  private readonly universalJoints: readonly number[];
  /** Screw joints (engine indices): their frames follow their coordinate's screw axis, their limits it (reframe). */
  private readonly screwJoints: readonly number[];
  /** The body constraints of kind distance (indices into description.loops), aimed every step (reframe). */
  private readonly distanceLoops: readonly number[];
  private readonly lastAnchors: Float64Array;
  /** A screw joint's frames, rate and pitch (screwFramesInto), reused by reframe. */
  private readonly screw = new Float64Array(SCREW_SIZE);
  private readonly anchors = new Float64Array(6);
  /**
   * Whether each muscle's tension acts as generalized forces (applyWrappedForces): it wraps, or it has a point on
   * a coupler's follower.
   */
  private readonly isWrapped: Uint8Array;
  private readonly anyWrapped: boolean;
  /** Per muscle: its tension if it is straight (else 0), and if it wraps (else 0). */
  private readonly straightTensions: Float64Array;
  private readonly wrappedTensions: Float64Array;
  /** The wrapped muscles' point forces: per body, then summed over each body's subtree (force, torque about O). */
  private readonly wrappedWrenches: Float64Array;
  private readonly wrappedMoving: Float64Array;
  /** Per CoordinateActuator: its coordinate (tree index) and optimal force. */
  private readonly actuators: readonly { readonly coordinate: number; readonly optimalForce: number }[];
  /** Per CoordinateLimitForce on an unheld coordinate: the coordinate (tree index) and its law in SI units. */
  private readonly limitForces: readonly { readonly coordinate: number; readonly law: LimitForceSI }[];
  /** The limited coordinates' values at the last step (their speed is the step's change over dt). */
  private readonly limitLast: Float64Array;
  /**
   * The PointToPointSprings, BushingForces, body actuators (their controls after the CoordinateActuators'),
   * PrescribedForces and path forces on the bodies (indices of description.bodies, -1 the ground).
   */
  private readonly elements: PlantForces;
  /** The path forces' point forces per body, and their moving points' generalized forces. */
  private readonly pathWrenches: Float64Array;
  private readonly pathMoving: Float64Array;
  /** The HuntCrossleyForces' contact sets, or null without any. */
  private readonly contact: ContactForces | null;
  /** The ElasticFoundationForces' mesh springs, or null without any. */
  private readonly elastic: ElasticFoundationForces | null;
  /** The SmoothSphereHalfSpaceForces; whether the model has contact forces of either kind. */
  private readonly smooth: readonly SmoothContact[];
  private readonly anyContact: boolean;
  /** Engine steps a step with contact at the least (options.contactSubsteps), and the wrenches with the contact forces. */
  private readonly contactSubsteps: number;
  /** The engine steps of the step being taken (the world's timestep is dt over them). */
  private engineSteps: number;
  /** The contacts' rates, noted at each step's start (null without contact). */
  private readonly contactRates: ContactRates | null;
  private readonly contactWrenches: Float64Array;
  /** The bodies the contact reads (its surfaces' and their hosts') and those its forces act on. */
  private readonly contactRead: Int32Array;
  private readonly contactHeld: Int32Array;
  /** The ground and the bodies' contact boxes (options.ground), or null. */
  readonly ground: ModelGround | null;
  /** Clamped ranges of universal and spherical joints (modelLimits.ts); null: none, or limitClamped false. */
  private readonly limits: ModelLimits | null;
  /**
   * The couplers' followers and the welded bodies (description.ts), parents first: the body, its tree joint, its
   * parent body (-1: ground), its joint's dependent coordinates (none when welded), its weight and local centre.
   */
  private readonly followers: readonly {
    readonly body: number;
    /** A welded body: BodyIO poses it (carried), carryFollowers moves its forces. */
    readonly welded: boolean;
    readonly treeJoint: number;
    readonly parent: number;
    readonly coordinates: readonly number[];
    readonly mass: number;
    readonly com: { readonly x: number; readonly y: number; readonly z: number };
    /** inverse(childOffset) of its joint, made once. */
    readonly childInverse: Transform;
    /** Its pose as poseFollowers hands it to Rapier (reused: no objects a step). */
    readonly translation: { x: number; y: number; z: number };
    readonly rotation: { x: number; y: number; z: number; w: number };
  }[];
  /** The followers' frames, rates and poses (poseFollowers, carryFollowers; S_ offsets). */
  private readonly followerScratch = new Float64Array(S_SIZE);
  /** Hosts carrying folded coupler followers: their folded mass and its centre in the host's frame. */
  private readonly folds: readonly {
    readonly body: number;
    readonly mass: number;
    readonly com: { readonly x: number; readonly y: number; readonly z: number };
  }[];
  private readonly gravity: readonly [number, number, number];
  /** The rigid tendons' force-velocity damping as implicit joint motors (muscleDamping.ts), or null. */
  private readonly damping: MuscleDamping | null;
  private fresh = false;

  static async create(model: AnyModel, options: ModelSimulationOptions = {}): Promise<ModelSimulation> {
    return new ModelSimulation(await loadRapier(), model, options);
  }

  private constructor(
    private readonly R: Rapier,
    model: AnyModel,
    options: ModelSimulationOptions,
  ) {
    super(model, { muscles: options.muscles, fiberInterval: options.fiberInterval ?? MODEL_FIBER_INTERVAL });
    this.dt = options.dt ?? DEFAULT_DT;
    const description = describeMultibody(model, {
      hold: options.hold,
      initial: options.initialPose,
      limitClamped: options.limitClamped,
    });
    this.description = description;
    const tree = description.tree;
    this.coordinateNames = tree.coordinates;
    this.bodyNames = description.bodies.map((b) => b.name);
    this.bodyParents = description.bodies.map((b) => b.parent);
    this.tree = tree;
    this.rw = buildMultibodyWorld(R, description, model.gravity, {
      dt: this.dt,
      solverIterations:
        options.solverIterations ??
        (hasContact(model)
          ? MODEL_CONTACT_SOLVER_ITERATIONS
          : description.bodies.some((b) => b.floor > 0)
            ? MODEL_FLOOR_SOLVER_ITERATIONS
            : MODEL_SOLVER_ITERATIONS),
      pgsIterations: options.pgsIterations ?? DEFAULT_PGS_ITERATIONS,
    });
    if (options.initialSpeeds) setInitialSpeeds(this.rw, description, options.initialSpeeds);
    this.ground = options.ground
      ? addModelGround(R, this.rw, description, model.gravity, options.ground)
      : null;
    this.io = new BodyIO(
      this.rw.world,
      this.rw.bodies,
      description.bodies.map((b) => b.mass.com),
      this.rw.scratch,
      weldedBodies(description),
    );
    this.reader = new MultibodyCoordinates(description);
    const mounted = {
      bodies: description.bodies.map((b) => ({
        parent: b.parent,
        modelBodies: [{ name: b.name, offset: IDENTITY_TRANSFORM }],
      })),
      joints: tree.joints.map((j) => ({ child: tree.bodyIndex.get(j.child)! - 1 })),
    };
    // MuscleGeometry reads the muscles' paths and wraps alone, which every class has.
    this.geometry = new MuscleGeometry(model as Model, mounted, { warmStart: options.warmStart ?? true });
    const nc = tree.coordinates.length;
    this.pathQ = new Float64Array(nc);
    // Where the clamped ranges are held, the paths see a clamped coordinate within its range (Rapier's limits let
    // it pass by a hair; a conditional point whose range ends there would flicker: simulation.ts
    // fillModelCoordinates). Where they are not (limitClamped false, as OpenSim's forward dynamics), the paths see
    // the coordinate where it is, as OpenSim's ConditionalPathPoints do (a MovingPathPoint clamps its own: point.ts).
    const held = options.limitClamped ?? true;
    this.clampLo = Float64Array.from(model.coordinates, (c) =>
      held && c.clamped ? c.range[0] : Number.NEGATIVE_INFINITY,
    );
    this.clampHi = Float64Array.from(model.coordinates, (c) =>
      held && c.clamped ? c.range[1] : Number.POSITIVE_INFINITY,
    );
    this.wrenches = new Float64Array(WRENCH_STRIDE * description.bodies.length);
    this.generalizedForces = new Float64Array(nc);
    this.moving = [
      ...new Set(
        model.muscles.flatMap((m) =>
          m.path.flatMap((p) =>
            p.type === 'moving' ? [p.x.coordinate, p.y.coordinate, p.z.coordinate] : [],
          ),
        ),
      ),
    ].map((name) => ({ coordinate: tree.coordinateIndex.get(name)! }));
    this.jointForces = new JointForces(tree, description.held);
    this.byRate = new Float64Array(nc);
    this.bySpeed = new Float64Array(nc);
    this.movingJoints = description.joints.flatMap((j, i) => (j.moving ? [i] : []));
    this.universalJoints = description.joints.flatMap((j, i) => (j.kind === 'universal' ? [i] : []));
    this.screwJoints = description.joints.flatMap((j, i) => (j.kind === 'screw' ? [i] : []));
    this.distanceLoops = description.loops.flatMap((l, i) => (l.kind === 'distance' ? [i] : []));
    this.lastAnchors = new Float64Array(6 * description.joints.length).fill(Number.NaN);

    // A muscle pulling on a follower (the quadriceps on the patella) acts as generalized forces too: as point
    // forces its pull across the knee loads the engine's knee joint, whose constraint gives (measured on
    // squatToStand hung from its foot with the quadriceps' wraps emptied: 0.171 deg off OpenSim as point forces,
    // 0.021 as generalized forces, as with their wraps).
    const onFollower = new Set(description.bodies.filter((b) => b.follows >= 0).map((b) => b.name));
    this.isWrapped = Uint8Array.from(model.muscles, (m) =>
      (m.wraps?.length ?? 0) > 0 || m.path.some((p) => onFollower.has(p.body)) ? 1 : 0,
    );
    this.anyWrapped = this.isWrapped.includes(1);
    this.straightTensions = new Float64Array(model.muscles.length);
    this.wrappedTensions = new Float64Array(model.muscles.length);
    this.wrappedWrenches = new Float64Array(WRENCH_STRIDE * description.bodies.length);
    this.wrappedMoving = new Float64Array(nc);
    const actuators = model.actuators ?? [];
    this.actuators = actuators.map((a) => {
      const coordinate = tree.coordinateIndex.get(a.coordinate);
      if (coordinate === undefined) {
        throw new Error(`CoordinateActuator ${a.name}: unknown coordinate ${a.coordinate}`);
      }
      return { coordinate, optimalForce: a.optimalForce };
    });
    this.limitForces = limitForcesOf(model, tree, description.held);
    this.limitLast = Float64Array.from(this.limitForces, (f) => description.initial[f.coordinate]!);
    this.elements = new PlantForces(model, forceBody(description), mounted, options.warmStart ?? true);
    const paths = this.elements.pathGeometry !== null;
    this.pathWrenches = new Float64Array(paths ? WRENCH_STRIDE * description.bodies.length : 0);
    this.pathMoving = new Float64Array(paths ? nc : 0);
    this.contact = model.contactForces?.length
      ? new ContactForces(contactSets(model, contactBody(description), weldHost(description)))
      : null;
    this.smooth = smoothContacts(
      model.smoothContacts ?? [],
      model.contactGeometry ?? [],
      contactBody(description),
      weldHost(description),
    );
    this.elastic = model.elasticForces?.length
      ? new ElasticFoundationForces(
          elasticSets(
            model,
            options.contactMeshes ?? new Map(),
            contactBody(description),
            weldHost(description),
          ),
        )
      : null;
    this.anyContact = hasContact(model);
    this.contactSubsteps = !this.anyContact
      ? 1
      : Math.max(1, Math.floor(options.contactSubsteps ?? MODEL_CONTACT_SUBSTEPS));
    this.contactWrenches = new Float64Array(!this.anyContact ? 0 : WRENCH_STRIDE * description.bodies.length);
    const surfaces = [
      ...(this.contact?.sets.flatMap((set) => set.surfaces) ?? []),
      ...(this.elastic?.sets.flatMap((set) => [
        ...set.pairs.flatMap((p) => [p.mesh, p.other]),
        ...set.meshPairs.flatMap((p) => [p.a, p.b]),
      ]) ?? []),
    ];
    const ordered = (xs: number[]) =>
      Int32Array.from([...new Set(xs.filter((b) => b >= 0))].sort((a, b) => a - b));
    this.contactRead = ordered([
      ...surfaces.flatMap((f) => [f.body, f.host]),
      ...this.smooth.flatMap((c) => [c.sphereBody, c.sphereHost, c.planeBody, c.planeHost]),
    ]);
    this.contactHeld = ordered([
      ...surfaces.map((f) => f.host),
      ...this.smooth.flatMap((c) => [c.sphereHost, c.planeHost]),
    ]);
    if (this.contactSubsteps > 1) this.rw.world.timestep = this.dt / this.contactSubsteps;
    this.engineSteps = this.contactSubsteps;
    // A fixed body moves under no force: its contacts set no rate.
    this.contactRates = this.anyContact
      ? new ContactRates(Float64Array.from(description.bodies, (b) => (b.fixed ? 0 : b.mass.mass)))
      : null;
    this.limits = (options.limitClamped ?? true) ? ModelLimits.of(description, model, this.dt) : null;
    this.gravity = model.gravity;
    this.followers = tree.joints.flatMap((j, k) => {
      const body = tree.bodyIndex.get(j.child)! - 1;
      const b = description.bodies[body]!;
      if (!carried(b)) return [];
      const coordinates = [...new Set(j.coordinates.filter((c) => c >= 0 && tree.dependent[c] === 1))];
      return [
        {
          body,
          welded: b.welded,
          treeJoint: k,
          parent: b.parent,
          coordinates,
          // A welded body's weight: Rapier's gravity on its host's folded mass, at its place (the weld holds it).
          mass: b.welded ? 0 : b.mass.mass,
          com: b.mass.com,
          childInverse: inverse(j.childOffset),
          translation: { x: 0, y: 0, z: 0 },
          rotation: { x: 0, y: 0, z: 0, w: 1 },
        },
      ];
    });
    // The mass floors' weight is taken back as the folds' is: a body of no mass weighs nothing in OpenSim.
    this.folds = [
      ...followerFolds(description),
      ...description.bodies.flatMap((b, body) =>
        b.floor > 0 ? [{ body, mass: b.floor, com: b.mass.com }] : [],
      ),
    ];
    for (const [name, u] of Object.entries(options.excitations ?? {})) this.setExcitation(name, u);
    this.readState();
    this.moveAnchors();
    this.fillPathCoordinates();
    this.updateLengths();
    this.muscles?.equilibrate(this.geometry.lengths);
    const damping =
      this.muscles === null || options.implicitDamping === false
        ? null
        : new MuscleDamping(
            R,
            this.rw.joints,
            description,
            this.muscles.models?.map((m) => m.rigidTendon) ?? this.muscles.names.map(() => false),
            this.reader.q,
            this.geometry.lengths,
          );
    this.damping = damping?.active ? damping : null;
    this.elements.startPaths(this.io.poses, this.pathQ);
  }

  /** MTU lengths at the current state (the compiled paths', wrapped where a muscle wraps). */
  private updateLengths(): void {
    this.geometry.updateLengths(this.io.poses, this.pathQ);
  }

  /**
   * Throws SimulationDiverged when a moving body's pose or angular velocity is not finite or it turns faster than
   * DIVERGED_TURN_RATE (the state is left as it is: its readouts still read it), so a run stops with a reason
   * rather than going on from a state the engine has given up on.
   */
  private checkDiverged(): void {
    const { poses, velocities } = this.io;
    const limit = DIVERGED_TURN_RATE * DIVERGED_TURN_RATE;
    for (let b = 0; b < this.bodyNames.length; b++) {
      const p = POSE_STRIDE * b;
      const v = VELOCITY_STRIDE * b;
      const wx = velocities[v + 3]!;
      const wy = velocities[v + 4]!;
      const wz = velocities[v + 5]!;
      const w2 = wx * wx + wy * wy + wz * wz;
      let finite = Number.isFinite(w2);
      for (let k = 0; k < POSE_STRIDE; k++) finite = finite && Number.isFinite(poses[p + k]!);
      if (finite && w2 <= limit) continue;
      const at = `the simulation diverged at t = ${this.time.toFixed(3)} s: body ${this.bodyNames[b]}`;
      throw new SimulationDiverged(
        finite
          ? `${at} turns at ${Math.sqrt(w2).toFixed(0)} rad/s (beyond ${DIVERGED_TURN_RATE}, which no body's motion reaches): the ${this.dt * 1000} ms fixed step cannot follow this model from this state`
          : `${at} has a pose or velocity that is not a number`,
      );
    }
  }

  private readState(): void {
    if (this.fresh) return;
    this.io.read();
    this.reader.update(this.io.poses);
    this.poseFollowers();
    this.fresh = true;
  }

  /**
   * The couplers' followers posed from their coordinates (the dependent ones just read) on their parents' poses,
   * in the pose array and in Rapier (kinematic bodies, teleported).
   */
  private poseFollowers(): void {
    const { tree } = this.description;
    const poses = this.io.poses;
    const x = this.followerScratch;
    for (const f of this.followers) {
      if (f.welded) continue;
      const j = tree.joints[f.treeJoint]!;
      // compose(compose(compose(parent, parentOffset), jointTransform), inverse(childOffset)), written out on
      // scratch arrays with transform.ts's operations in its order: A = parent frame F, B = A X_FM, P = B X_M^-1.
      offsetInGround(poses, f.parent, j.parentOffset, x, S_A);
      jointTransformInto(j, this.reader.q, x, S_X);
      m3.multiplyInto(x, S_A, x, S_X, x, S_B);
      composeTranslation(x, S_A, x[S_X + 9]!, x[S_X + 10]!, x[S_X + 11]!, x, S_B + 9);
      const inv = f.childInverse;
      for (let i = 0; i < 9; i++) x[S_M + i] = inv.rotation[i]!;
      m3.multiplyInto(x, S_B, x, S_M, x, S_P);
      const t = inv.translation;
      composeTranslation(x, S_B, t.x, t.y, t.z, x, S_P + 9);
      fromMat3Into(x, S_P, x, S_Q);
      const o = POSE_STRIDE * f.body;
      const tr = f.translation;
      tr.x = x[S_P + 9]!;
      tr.y = x[S_P + 10]!;
      tr.z = x[S_P + 11]!;
      const r = f.rotation;
      r.x = x[S_Q]!;
      r.y = x[S_Q + 1]!;
      r.z = x[S_Q + 2]!;
      r.w = x[S_Q + 3]!;
      poses[o] = tr.x;
      poses[o + 1] = tr.y;
      poses[o + 2] = tr.z;
      poses[o + 3] = r.x;
      poses[o + 4] = r.y;
      poses[o + 5] = r.z;
      poses[o + 6] = r.w;
      // transformPoint(pose, com).
      composeTranslation(x, S_P, f.com.x, f.com.y, f.com.z, this.io.coms, 3 * f.body);
      const engine = this.rw.bodies[f.body]!;
      engine.setTranslation(tr, false);
      engine.setRotation(r, false);
    }
  }

  private fillPathCoordinates(): void {
    const q = this.reader.q;
    for (let i = 0; i < q.length; i++) {
      this.pathQ[i] = Math.min(this.clampHi[i]!, Math.max(this.clampLo[i]!, q[i]!));
    }
  }

  protected override stepOnce(): void {
    this.readState();
    this.checkDiverged();
    this.fillPathCoordinates();
    const io = this.io;
    const w = this.wrenches;
    w.fill(0);
    if (this.muscles !== null) {
      this.updateLengths();
      this.muscles.step(this.geometry.lengths, this.dt);
      if (this.anyWrapped) this.applyWrappedForces();
      else this.geometry.applyTensions(this.muscles.tensions, io.poses, w, this.generalizedForces);
      for (const m of this.moving) {
        const tau = this.generalizedForces[m.coordinate]!;
        if (tau !== 0) this.byRate[m.coordinate] = this.byRate[m.coordinate]! + tau;
      }
      if (this.damping !== null) {
        const set = this.muscles;
        if (this.damping.readsLinear) io.readLinear();
        this.damping.apply(
          (l, v, out) => set.speedSlopes(l, v, out),
          this.geometry,
          this.jointForces,
          io.poses,
          io.velocities,
          this.reader.q,
          this.geometry.lengths,
          this.dt,
        );
      }
    }
    this.actuators.forEach((a, k) => {
      const tau = a.optimalForce * this.controls[k]!;
      if (tau !== 0) this.bySpeed[a.coordinate] = this.bySpeed[a.coordinate]! + tau;
    });
    for (let k = 0; k < this.limitForces.length; k++) {
      const { coordinate, law } = this.limitForces[k]!;
      const q = this.reader.q[coordinate]!;
      // The speed over the last step: the engine moves each body by its new velocity times dt (symplectic Euler).
      const qdot = (q - this.limitLast[k]!) / this.dt;
      this.limitLast[k] = q;
      const tau = limitForce(law, q, qdot);
      if (tau !== 0) this.bySpeed[coordinate] = this.bySpeed[coordinate]! + tau;
    }
    this.addBodyForces();
    if (this.followers.length > 0) this.carryFollowers();
    this.limits?.add(this.reader.q, io.poses, io.velocities, this.byRate);
    this.applyGeneralizedForces();
    this.moveAnchors();
    this.reframe();
    if (!this.anyContact) {
      io.holdWrenches(w);
      this.rw.step();
    } else this.stepContact(w);
    this.fresh = false;
    this.stepCount++;
  }

  /**
   * The springs', bushings', body actuators' and PrescribedForces' forces on their bodies (into the wrenches) at
   * the poses and velocities read back (the PrescribedForces' at the step's start time), and the path forces'
   * tensions as the generalized forces of their point forces (into bySpeed).
   */
  private addBodyForces(): void {
    const io = this.io;
    const e = this.elements;
    if (e.readsVelocities) io.readLinear();
    e.addWrenches(this.time, this.controls, this.actuators.length, io.poses, io.velocities, this.wrenches);
    const g = e.updateTensions(io.poses, this.pathQ, this.dt);
    if (g === null) return;
    const sub = this.pathWrenches;
    sub.fill(0);
    this.pathMoving.fill(0);
    g.applyTensions(e.pathTensions, io.poses, sub, this.pathMoving);
    // Their moving points' share (zero on the coordinates no moving point of theirs follows).
    for (let c = 0; c < this.pathMoving.length; c++) {
      const tau = this.pathMoving[c]!;
      if (tau !== 0) this.bySpeed[c] = this.bySpeed[c]! + tau;
    }
    this.jointForces.addGeneralizedForces(io.poses, this.reader.q, sub, this.bySpeed);
  }

  /**
   * The engine's step in contactSubsteps steps of dt / contactSubsteps, the contact forces evaluated at the
   * bodies' poses and velocities read back before each, the step's other wrenches `w` held through all.
   */
  private stepContact(w: Float64Array): void {
    const io = this.io;
    const cw = this.contactWrenches;
    for (let k = 0; k < this.engineSteps; k++) {
      if (k === 0) io.readLinear();
      else io.readBodies(this.contactRead);
      cw.set(w);
      // The step's engine steps follow the contacts' rates at its start.
      const rates = k === 0 ? this.contactRates : null;
      rates?.reset();
      this.contact?.add(io.poses, io.velocities, cw, rates);
      this.elastic?.add(io.poses, io.velocities, cw, rates);
      for (const c of this.smooth) addSmoothContactWrenches(c, io.poses, io.velocities, cw, rates);
      if (rates !== null) {
        const n = contactSubstepsFor(rates.rate, this.dt, this.contactSubsteps);
        if (n !== this.engineSteps) {
          this.engineSteps = n;
          this.rw.world.timestep = this.dt / n;
        }
      }
      // After the first, only the contact forces' bodies' wrenches change: the others keep what they hold.
      if (k === 0) io.holdWrenches(cw);
      else io.holdBodies(cw, this.contactHeld);
      this.rw.step();
    }
  }

  /**
   * The straight muscles' tensions as point forces on the bodies (into `wrenches`, their moving points' into
   * `generalizedForces`), the wrapped muscles' as the generalized forces of their point forces (into bySpeed:
   * per unit speed of each unheld coordinate, the work of the forces on the bodies its joint moves), which
   * applyGeneralizedForces applies along the joints. Measured against OpenSim (forwardModels.test.ts, arm26):
   * the wrapped muscles' point forces applied on the bodies as the straight ones' put the shoulder 0.30 deg off
   * with the triceps (0.08 as generalized forces): at the wrap objects the forces press the joints, whose
   * engine constraints give.
   */
  private applyWrappedForces(): void {
    const tensions = this.muscles!.tensions;
    for (let m = 0; m < tensions.length; m++) {
      const wraps = this.isWrapped[m] === 1;
      this.straightTensions[m] = wraps ? 0 : tensions[m]!;
      this.wrappedTensions[m] = wraps ? tensions[m]! : 0;
    }
    const poses = this.io.poses;
    this.geometry.applyTensions(this.straightTensions, poses, this.wrenches, this.generalizedForces);
    const sub = this.wrappedWrenches;
    sub.fill(0);
    this.geometry.applyTensions(this.wrappedTensions, poses, sub, this.wrappedMoving);
    for (const m of this.moving) {
      const tau = this.wrappedMoving[m.coordinate]!;
      if (tau !== 0) this.bySpeed[m.coordinate] = this.bySpeed[m.coordinate]! + tau;
    }
    this.jointForces.addGeneralizedForces(poses, this.reader.q, sub, this.bySpeed);
  }

  /**
   * Every force on a coupler's follower (any point forces in `wrenches`, though a muscle with a point on it acts
   * as generalized forces, and its weight: a kinematic body feels neither) where OpenSim's constraint carries it,
   * followers' children first: on its
   * parent as a rigid part of it (the same force, its torque moved to the parent's origin), and on its joint's
   * dependent coordinates as the generalized force of the wrench along the joint's motion per unit rate; the
   * wrapped muscles' share on it is already there (applyWrappedForces: the subtrees' wrenches). The followers'
   * folded weight, which Rapier applies on the hosts at the initial pose, is taken back (a welded body's is
   * left there: the weld holds it where it was, so Rapier's is its own, and its entry carries no weight), and the dependent
   * coordinates' generalized forces (byRate and bySpeed) pass to their independent coordinates times
   * scale f'(q_indep), couplers last first so chains reach their first coordinate.
   */
  private carryFollowers(): void {
    const { tree } = this.description;
    const poses = this.io.poses;
    const q = this.reader.q;
    const w = this.wrenches;
    const x = this.followerScratch;
    const g = this.gravity;
    const gx = g[0];
    const gy = g[1];
    const gz = g[2];
    for (let i = this.followers.length - 1; i >= 0; i--) {
      const f = this.followers[i]!;
      const o = WRENCH_STRIDE * f.body;
      const p = POSE_STRIDE * f.body;
      const ox = poses[p]!;
      const oy = poses[p + 1]!;
      const oz = poses[p + 2]!;
      // Its weight at its centre of mass, added to the wrench about its origin.
      const rx = this.io.coms[3 * f.body]! - ox;
      const ry = this.io.coms[3 * f.body + 1]! - oy;
      const rz = this.io.coms[3 * f.body + 2]! - oz;
      const fx = w[o]! + f.mass * gx;
      const fy = w[o + 1]! + f.mass * gy;
      const fz = w[o + 2]! + f.mass * gz;
      const tx = w[o + 3]! + f.mass * (ry * gz - rz * gy);
      const ty = w[o + 4]! + f.mass * (rz * gx - rx * gz);
      const tz = w[o + 5]! + f.mass * (rx * gy - ry * gx);
      if (f.coordinates.length > 0) {
        const j = tree.joints[f.treeJoint]!;
        // compose(parent or IDENTITY_TRANSFORM, parentOffset) and compose(poseOf(body), childOffset).
        offsetInGround(poses, f.parent, j.parentOffset, x, S_A);
        offsetInGround(poses, f.body, j.childOffset, x, S_B);
        // The torque about M's origin: tau_O + (O - M) x F.
        const dx = ox - x[S_B + 9]!;
        const dy = oy - x[S_B + 10]!;
        const dz = oz - x[S_B + 11]!;
        const mx = tx + dy * fz - dz * fy;
        const my = ty + dz * fx - dx * fz;
        const mz = tz + dx * fy - dy * fx;
        for (const c of f.coordinates) {
          jointRatesInto(j, q, c, x, S_X);
          // m3.apply(frameF.rotation, angular) and (..., linear).
          const ax = x[S_X]!;
          const ay = x[S_X + 1]!;
          const az = x[S_X + 2]!;
          const lx = x[S_X + 3]!;
          const ly = x[S_X + 4]!;
          const lz = x[S_X + 5]!;
          const awx = x[S_A]! * ax + x[S_A + 1]! * ay + x[S_A + 2]! * az;
          const awy = x[S_A + 3]! * ax + x[S_A + 4]! * ay + x[S_A + 5]! * az;
          const awz = x[S_A + 6]! * ax + x[S_A + 7]! * ay + x[S_A + 8]! * az;
          const vx = x[S_A]! * lx + x[S_A + 1]! * ly + x[S_A + 2]! * lz;
          const vy = x[S_A + 3]! * lx + x[S_A + 4]! * ly + x[S_A + 5]! * lz;
          const vz = x[S_A + 6]! * lx + x[S_A + 7]! * ly + x[S_A + 8]! * lz;
          const tau = fx * vx + fy * vy + fz * vz + mx * awx + my * awy + mz * awz;
          this.byRate[c] = this.byRate[c]! + tau;
        }
      }
      if (f.parent >= 0) {
        const pp = POSE_STRIDE * f.parent;
        const ex = ox - poses[pp]!;
        const ey = oy - poses[pp + 1]!;
        const ez = oz - poses[pp + 2]!;
        addWrench(
          w,
          f.parent,
          fx,
          fy,
          fz,
          tx + ey * fz - ez * fy,
          ty + ez * fx - ex * fz,
          tz + ex * fy - ey * fx,
        );
      }
      for (let k = 0; k < WRENCH_STRIDE; k++) w[o + k] = 0;
    }
    for (const h of this.folds) {
      // m3.apply(poseOf(poses, body).rotation, com).
      quatToMatrix(poses, POSE_STRIDE * h.body + 3, x, S_A);
      const c = h.com;
      const rx = x[S_A]! * c.x + x[S_A + 1]! * c.y + x[S_A + 2]! * c.z;
      const ry = x[S_A + 3]! * c.x + x[S_A + 4]! * c.y + x[S_A + 5]! * c.z;
      const rz = x[S_A + 6]! * c.x + x[S_A + 7]! * c.y + x[S_A + 8]! * c.z;
      addWrench(
        w,
        h.body,
        -h.mass * gx,
        -h.mass * gy,
        -h.mass * gz,
        -h.mass * (ry * gz - rz * gy),
        -h.mass * (rz * gx - rx * gz),
        -h.mass * (rx * gy - ry * gx),
      );
    }
    const couplers = tree.couplers;
    for (let k = couplers.length - 1; k >= 0; k--) {
      const c = couplers[k]!;
      const rate = c.scale * c.function.derivative(q[c.independent]!);
      this.byRate[c.independent] = this.byRate[c.independent]! + rate * this.byRate[c.dependent]!;
      this.bySpeed[c.independent] = this.bySpeed[c.independent]! + rate * this.bySpeed[c.dependent]!;
      this.byRate[c.dependent] = 0;
      this.bySpeed[c.dependent] = 0;
    }
  }

  /**
   * The step's generalized forces (byRate: per unit coordinate rate, the moving points' and the limits'; bySpeed:
   * per unit speed, the wrapped muscles' and the actuators') as one wrench pair per joint (jointForces.ts), into
   * the wrenches. Clears both.
   */
  private applyGeneralizedForces(): void {
    this.jointForces.applyGeneralizedForces(
      this.io.poses,
      this.reader.q,
      this.byRate,
      this.bySpeed,
      this.wrenches,
    );
  }

  /**
   * Universal joints' engine frames onto their two axes at the current angles, screw joints' onto their screw
   * axis at the current coordinate with their limits from there, distance loops' along the line between their
   * points (description.ts).
   */
  private reframe(): void {
    const raw = this.rw.world.impulseJoints.raw;
    for (const i of this.screwJoints) {
      const joint = this.description.joints[i]!;
      const q = this.reader.q;
      const screw = this.screw;
      // Where the joint stops turning it has no axis: the last frames stay (the engine's angle runs on from them).
      if (!screwFramesInto(joint.motion, joint, q, screw)) continue;
      if (joint.parentInHost !== null) frameOnHost(joint.parentInHost, screw, SCREW_FRAME1);
      const engine = this.rw.joints[i]!;
      setFrameFrom(this.R, raw, engine.handle, 1, screw, SCREW_FRAME1, this.rw.scratch);
      setFrameFrom(this.R, raw, engine.handle, 2, screw, SCREW_FRAME2, this.rw.scratch);
      const limits = screwLimits(joint, q[joint.coordinate]!, screw[SCREW_RATE]!);
      if (limits !== null) (engine as RAPIER.RevoluteImpulseJoint).setLimits(limits[0], limits[1]);
    }
    for (const i of this.universalJoints) {
      const joint = this.description.joints[i]!;
      const { frame1, frame2 } = universalFrames(joint.motion, joint, this.reader.q);
      const h = this.rw.joints[i]!.handle;
      setFrame(this.R, raw, h, 1, joint.parentInHost === null ? frame1 : compose(joint.parentInHost, frame1));
      setFrame(this.R, raw, h, 2, frame2);
    }
    if (this.distanceLoops.length > 0) this.io.readLinear();
    for (const i of this.distanceLoops) {
      // Where the two points coincide the last frames stay.
      const frames = distanceFrames(this.description.loops[i]!, this.io.poses, this.io.velocities, this.dt);
      if (frames === null) continue;
      const h = this.rw.loops[i]!.handle;
      setFrame(this.R, raw, h, 1, frames.frame1);
      setFrame(this.R, raw, h, 2, frames.frame2);
    }
  }

  /** Moving revolutes' anchors to their instantaneous centre at the current angle. */
  private moveAnchors(): void {
    const a = this.anchors;
    for (const i of this.movingJoints) {
      const joint = this.description.joints[i]!;
      movingAnchors(joint, this.reader.q, a);
      if (joint.parentInHost !== null) {
        const p = transformPoint(joint.parentInHost, { x: a[0]!, y: a[1]!, z: a[2]! });
        a[0] = p.x;
        a[1] = p.y;
        a[2] = p.z;
      }
      // NaN (never set) compares false: the first call always sets them.
      let moved = 0;
      for (let k = 0; k < 6; k++) moved = Math.max(moved, Math.abs(a[k]! - this.lastAnchors[6 * i + k]!));
      if (moved < ANCHOR_TOLERANCE) continue;
      this.lastAnchors.set(a, 6 * i);
      setJointAnchors(this.rw.world, this.rw.scratch, this.rw.joints[i]!.handle, a);
    }
  }

  /** Every coordinate (rad, m) in coordinateNames order, at the current state. */
  coordinates<T extends Readout = Float64Array>(out?: T): T {
    const target = out ?? (new Float64Array(this.coordinateNames.length) as T);
    this.readState();
    target.set(this.reader.q);
    return target;
  }

  /** Body frame poses (POSE_STRIDE a body, bodyNames order) at the current state. */
  bodyTransforms<T extends Readout = Float64Array>(out?: T): T {
    const target = out ?? (new Float64Array(POSE_STRIDE * this.bodyNames.length) as T);
    this.readState();
    target.set(this.io.poses);
    return target;
  }

  /** Body frame velocities (VELOCITY_STRIDE a body: its origin's, then its angular velocity, in ground) now. */
  bodyVelocities<T extends Readout = Float64Array>(out?: T): T {
    const target = out ?? (new Float64Array(VELOCITY_STRIDE * this.bodyNames.length) as T);
    this.readState();
    this.io.readLinear();
    target.set(this.io.velocities);
    return target;
  }

  /** The lowest point of the contact boxes along the up direction (m), at the current state; NaN without ground. */
  lowestContactPoint(): number {
    if (this.ground === null) return Number.NaN;
    this.readState();
    return this.ground.lowest(this.io.poses);
  }

  /** Releases the Rapier world. */
  free(): void {
    this.rw.free();
  }
}

/**
 * Every moving engine body's velocity at the initial coordinates for the given speeds (bodyVelocities: the
 * joints' motions per unit speed), its centre of mass's linear velocity as Rapier takes it.
 */
function setInitialSpeeds(
  rw: MultibodyWorld,
  description: MultibodyDescription,
  speeds: Readonly<Record<string, number>>,
): void {
  const tree = description.tree;
  const u = new Float64Array(tree.coordinates.length);
  let any = false;
  for (const [name, speed] of Object.entries(speeds)) {
    const c = tree.coordinateIndex.get(name);
    if (c === undefined) throw new Error(`initial speeds: unknown coordinate ${name}`);
    if (!Number.isFinite(speed))
      throw new Error(`initial speeds: ${name} must be a finite number, got ${speed}`);
    if (description.held[c] || tree.dependent[c] === 1) continue;
    u[c] = speed;
    any ||= speed !== 0;
  }
  if (!any) return;
  const velocities = bodyVelocities(tree, description.initial, u);
  description.bodies.forEach((b, i) => {
    if (b.fixed || carried(b)) return;
    const { angular: w, linear: v } = velocities[i + 1]!;
    // v_com = v_origin + w x (R com), the engine body's centre (a host's with what it carries).
    const r = m3.apply(b.pose.rotation, b.mass.com);
    const body = rw.bodies[i]!;
    body.setAngvel({ x: w.x, y: w.y, z: w.z }, true);
    body.setLinvel(
      {
        x: v.x + (w.y * r.z - w.z * r.y),
        y: v.y + (w.z * r.x - w.x * r.z),
        z: v.z + (w.x * r.y - w.y * r.x),
      },
      true,
    );
  });
}

/**
 * A spring's or bushing's body as an index of the description's bodies (-1: the ground); a coupler's follower is
 * posed (a spring on it acts, carried as any force on it: carryFollowers) but its engine velocity is not its
 * motion's, so a force that reads velocities (`velocities`) refuses it. A welded body's velocity is its host's
 * rigid motion (BodyIO's carried bodies).
 */
function forceBody(
  description: MultibodyDescription,
): (force: string, velocities: boolean) => (body: string) => number {
  const index = new Map(description.bodies.map((b, i) => [b.name, i]));
  return (force, velocities) => (body) => {
    if (body === 'ground') return -1;
    const i = index.get(body);
    if (i === undefined) throw new Error(`${force}: unknown body ${body}`);
    if (velocities && description.bodies[i]!.follows >= 0)
      throw new Error(`${force} on ${body}, which a coupler poses, is not supported`);
    return i;
  };
}

/** Whether the model has contact forces (HuntCrossley, SmoothSphereHalfSpace or ElasticFoundation): the contact steps. */
function hasContact(model: AnyModel): boolean {
  return (
    (model.contactForces?.length ?? 0) > 0 ||
    (model.smoothContacts?.length ?? 0) > 0 ||
    (model.elasticForces?.length ?? 0) > 0
  );
}

/**
 * A contact geometry's body as an index of the description's bodies (a fixed body too); a coupler's follower,
 * whose engine velocity is not its motion's, is refused (a welded body's is its host's rigid motion).
 */
function contactBody(description: MultibodyDescription): (body: string) => number | undefined {
  const index = new Map(description.bodies.map((b, i) => [b.name, i]));
  return (body) => {
    const i = index.get(body);
    if (i !== undefined && description.bodies[i]!.follows >= 0)
      throw new Error(`contact geometry on ${body}, which a coupler poses, is not supported`);
    return i;
  };
}

/**
 * Each host's share of its couplers' followers (their mass and centre in its frame at the initial pose), whose
 * weight carryFollowers moves from there to where the followers are; a welded body's share stays put, as it does.
 */
function followerFolds(
  description: MultibodyDescription,
): { body: number; mass: number; com: { x: number; y: number; z: number } }[] {
  const parts = new Map<number, MassProps[]>();
  for (const b of description.bodies) {
    if (b.follows < 0 || b.host < 0 || description.bodies[b.host]!.fixed || !(b.mass.mass > 0)) continue;
    const inHost = compose(inverse(description.bodies[b.host]!.pose), b.pose);
    parts.set(b.host, [...(parts.get(b.host) ?? []), expressIn(inHost, b.mass)]);
  }
  return [...parts].map(([body, masses]) => {
    const folded = combine(masses);
    return { body, mass: folded.mass, com: folded.com };
  });
}

/**
 * A frame at m[o..o+11] (rotation row-major, then translation) in a welded parent's frame, put into its host's
 * by the weld's transform (the parent's frame in the host's), in place.
 */
function frameOnHost(parentInHost: Transform, m: Float64Array, o: number): void {
  const frame: Transform = {
    rotation: [m[o]!, m[o + 1]!, m[o + 2]!, m[o + 3]!, m[o + 4]!, m[o + 5]!, m[o + 6]!, m[o + 7]!, m[o + 8]!],
    translation: { x: m[o + 9]!, y: m[o + 10]!, z: m[o + 11]! },
  };
  const on = compose(parentInHost, frame);
  for (let k = 0; k < 9; k++) m[o + k] = on.rotation[k]!;
  m[o + 9] = on.translation.x;
  m[o + 10] = on.translation.y;
  m[o + 11] = on.translation.z;
}

/** The welded bodies as BodyIO carries them: each on its host, its frame there at the initial pose. */
function weldedBodies(description: MultibodyDescription): CarriedBody[] {
  return description.bodies.flatMap((b, body) => {
    if (!b.welded) return [];
    const inHost = compose(inverse(description.bodies[b.host]!.pose), b.pose);
    return [{ body, host: b.host, rotation: fromMat3(inHost.rotation), translation: inHost.translation }];
  });
}

/** Adds a wrench (force, torque about the body's origin, ground) to body b's entry of out (WRENCH_STRIDE). */
function addWrench(
  out: Float64Array,
  b: number,
  fx: number,
  fy: number,
  fz: number,
  tx: number,
  ty: number,
  tz: number,
): void {
  const o = WRENCH_STRIDE * b;
  out[o] = out[o]! + fx;
  out[o + 1] = out[o + 1]! + fy;
  out[o + 2] = out[o + 2]! + fz;
  out[o + 3] = out[o + 3]! + tx;
  out[o + 4] = out[o + 4]! + ty;
  out[o + 5] = out[o + 5]! + tz;
}

/** Offsets into the followers' scratch: transforms as rotation (9, row-major) then translation (3). */
const S_A = 0;
const S_X = 12;
const S_B = 24;
const S_M = 36;
const S_P = 48;
const S_Q = 60;
const S_SIZE = 64;

/**
 * compose's translation of a (m[mo..mo+8], m[mo+9..mo+11]) with a translation (x, y, z): m3.apply then add,
 * into out[o..o+2].
 */
function composeTranslation(
  m: Float64Array,
  mo: number,
  x: number,
  y: number,
  z: number,
  out: Float64Array,
  o: number,
): void {
  out[o] = m[mo]! * x + m[mo + 1]! * y + m[mo + 2]! * z + m[mo + 9]!;
  out[o + 1] = m[mo + 3]! * x + m[mo + 4]! * y + m[mo + 5]! * z + m[mo + 10]!;
  out[o + 2] = m[mo + 6]! * x + m[mo + 7]! * y + m[mo + 8]! * z + m[mo + 11]!;
}
