// The worker's model mode: an OpenSim model the page sent as .osim text, read by src/model/osim and simulated
// body for body by ModelSimulation, beside the gait2392 ragdoll (which is held meanwhile). What the page needs
// to show it (ModelInfo: muscles with the joints they cross, coordinates, bodies' mass properties) and its
// frames (poses, muscle lines, readouts) come from here; workerHost.ts routes the messages.
import { GROUND, kinematicTree } from '../model/kinematics/tree.ts';
import { IDENTITY_TRANSFORM } from '../model/math/transform.ts';
import { type ContactTriangleMesh, contactMeshesOf } from '../model/mesh/contactMesh.ts';
import { parseOsim } from '../model/osim/parse.ts';
import { MuscleGeometry } from '../model/ragdoll/muscleGeometry.ts';
import {
  type AnyModel,
  bodyActuatorClass,
  jointCoordinateNames,
  type Model,
  type MuscleClass,
  muscleClassOf,
} from '../model/schema.ts';
import type { ModelPlant } from '../sim/modelPlant.ts';
import type { ModelSimulationOptions } from '../sim/modelSimulation.ts';
import {
  B_COM,
  B_COP,
  type ContactShape,
  type FrameBuffers,
  type LayoutConfig,
  M_ACTIVATION,
  M_EXCITATION,
  M_FIBER_LENGTH,
  M_FORCE,
  M_POINT_COUNT,
  type ModelInfo,
  MUSCLE_STRIDE,
  type PelvisMode,
  type SegmentShape,
  type SimLayout,
} from './protocol.ts';
import { WrappedLines } from './wrappedLines.ts';

/** Builds a model's plant (worker.ts: createModelPlant; tests the same). */
export type CreateModelSimulation = (model: AnyModel, options: ModelSimulationOptions) => Promise<ModelPlant>;

/** A model the page sent that cannot be read or simulated: the message names the element and what is wrong. */
export class ModelRefusal extends Error {
  override name = 'ModelRefusal';
}

/** Reads an .osim text; the reader's own error (naming the element) becomes a ModelRefusal. */
export function readModelText(text: string, name: string): AnyModel {
  try {
    return parseOsim(text, name === '' ? 'model.osim' : name);
  } catch (e) {
    throw new ModelRefusal(`${name === '' ? 'the model' : name}: ${reasonOf(e)}`);
  }
}

/**
 * The model's ContactMeshes from the files the page sent (by base name, lower case, as the page sorts the
 * dropped files); one missing or unreadable is a ModelRefusal naming the ContactMesh and its file.
 */
export function contactMeshesFrom(
  model: AnyModel,
  files: Readonly<Record<string, Uint8Array>>,
  name: string,
): Map<string, ContactTriangleMesh> {
  const key = (file: string) => (file.split(/[\\/]/).at(-1) ?? file).toLowerCase();
  try {
    return contactMeshesOf(
      model,
      (file) => (Object.hasOwn(files, key(file)) ? files[key(file)]! : null),
      'was not among the files given with the model (drop or pick it with the .osim)',
    );
  } catch (e) {
    throw new ModelRefusal(`${name === '' ? 'the model' : name}: ${reasonOf(e)}`);
  }
}

function reasonOf(e: unknown): string {
  return (e instanceof Error ? e.message : String(e)).split('\n')[0]!;
}

/** The coordinates of the joints that hang from ground. */
export function rootCoordinates(model: AnyModel): string[] {
  return model.joints.filter((j) => j.parent === 'ground').flatMap((j) => jointCoordinateNames(j));
}

/**
 * Whether the model has contact forces of its own (HuntCrossley, SmoothSphereHalfSpace, ElasticFoundation): free,
 * its root stands on them, as the file says, without the contact boxes and ground a model without any is given.
 */
export function ownContact(model: AnyModel): boolean {
  return (
    (model.contactForces?.length ?? 0) > 0 ||
    (model.smoothContacts?.length ?? 0) > 0 ||
    (model.elasticForces?.length ?? 0) > 0
  );
}

/**
 * Whether a root joint lets the model float: six coordinates (a FreeJoint, a pelvis CustomJoint), three that
 * move it in a plane, one rotation and two translations (a PlanarJoint, the pelvis of OpenSim's 2D models), or
 * five, three rotations and two translations (a pelvis CustomJoint whose third translation has no coordinate).
 */
export function floats(model: AnyModel): boolean {
  const translates = new Set(
    model.coordinates.filter((c) => c.motionType === 'translational').map((c) => c.name),
  );
  return model.joints.some((j) => {
    if (j.parent !== 'ground') return false;
    const names = jointCoordinateNames(j);
    const translations = names.filter((n) => translates.has(n)).length;
    return names.length === 6 || ((names.length === 3 || names.length === 5) && translations === 2);
  });
}

/**
 * The joints a muscle crosses: every joint with a coordinate on the tree paths between the bodies its path
 * points are on, in the model's joint order; a joint whose coordinates all follow couplers counts as the joints
 * of their independent coordinates (the wrist's carpal rows: flexion's and deviation's joints), a weld as none.
 */
export function crossedJoints(model: AnyModel, muscle: AnyModel['muscles'][number]): string[] {
  const tree = kinematicTree(model);
  // A coupler's dependent coordinate -> the coordinate its chain of couplers starts from.
  const independent = (c: number): number => {
    for (let k = c; ; ) {
      const coupler = tree.couplers.find((x) => x.dependent === k);
      if (coupler === undefined) return k;
      k = coupler.independent;
    }
  };
  const jointOf = (c: number) => tree.joints.find((j) => j.coordinates.includes(c))!.name;
  const bodies = [...new Set(muscle.path.map((p) => tree.bodyIndex.get(p.body)!))];
  const chain = (b: number): number[] => {
    const out: number[] = [];
    for (let k = b; k > 0; k = tree.parentOfBody[k]!) out.push(k);
    return out;
  };
  const crossed = new Set<string>();
  for (let i = 0; i < bodies.length; i++) {
    for (let j = i + 1; j < bodies.length; j++) {
      const a = chain(bodies[i]!);
      const b = chain(bodies[j]!);
      const common = new Set(a.filter((x) => b.includes(x)));
      for (const k of [...a, ...b]) {
        if (common.has(k)) continue;
        const joint = tree.joints[tree.jointOfBody[k]!]!;
        const own = joint.coordinates.filter((c) => c >= 0);
        if (own.some((c) => tree.dependent[c] === 0)) crossed.add(joint.name);
        else for (const c of own) crossed.add(jointOf(independent(c)));
      }
    }
  }
  return model.joints.map((j) => j.name).filter((n) => crossed.has(n));
}

/** The side a name says ("_r"/"_l" at the end, "r_"/"l_" at the start), or null. */
export function sideOfName(name: string): 'r' | 'l' | null {
  const m = /_([rl])$/i.exec(name) ?? /^([rl])_/i.exec(name);
  return m ? (m[1]!.toLowerCase() as 'r' | 'l') : null;
}

/** What the page shows of a loaded model. */
export function modelInfo(
  model: AnyModel,
  name: string,
  pelvis: PelvisMode | null,
  warnings: string[],
): ModelInfo {
  const jointsBy = new Map(model.joints.map((j) => [j.name, j]));
  const dependents = new Set((model.constraints ?? []).map((c) => c.dependent));
  return {
    name,
    muscles: model.muscles.map((m) => {
      const joints = crossedJoints(model, m);
      const jointSide = joints
        .map((j) => sideOfName(j) ?? sideOfName(jointsBy.get(j)!.child))
        .find((s) => s !== null);
      return {
        name: m.name,
        label: m.label,
        side: m.side ?? sideOfName(m.name) ?? jointSide ?? null,
        joints,
        optimalFiberLength: m.optimalFiberLength,
      };
    }),
    coordinates: model.coordinates.map((c) => ({
      name: c.name,
      joint: c.joint,
      motionType: c.motionType,
      range: [c.range[0], c.range[1]],
      locked: c.locked,
      dependent: dependents.has(c.name),
    })),
    bodies: model.bodies.map((b) => ({
      name: b.name,
      mass: b.mass,
      massCenter: [b.massCenter[0], b.massCenter[1], b.massCenter[2]],
      inertia: [...b.inertia],
    })),
    actuators: [
      ...(model.actuators ?? []).map((a) => ({
        name: a.name,
        coordinate: a.coordinate,
        optimalForce: a.optimalForce,
        minControl: a.minControl ?? null,
        maxControl: a.maxControl ?? null,
      })),
      ...(model.bodyActuators ?? []).map((a) => ({
        name: a.name,
        coordinate: '',
        onBodies: {
          className: bodyActuatorClass(a),
          bodies: a.kind === 'point' ? [a.body] : [a.bodyA, a.bodyB],
          unit:
            a.kind === 'torque'
              ? ('N m' as const)
              : a.kind === 'twoPoints' && a.restLength !== undefined
                ? ('N/m' as const)
                : ('N' as const),
        },
        optimalForce: a.optimalForce,
        minControl: a.minControl ?? null,
        maxControl: a.maxControl ?? null,
      })),
    ],
    muscleClasses: muscleClassCounts(model),
    contactShapes: (model.contactGeometry ?? []).flatMap((g): ContactShape[] => {
      if (g.kind === 'halfSpace' || g.body === GROUND) return [];
      const frame = {
        name: g.name,
        body: g.body,
        location: [g.location[0], g.location[1], g.location[2]] as const,
        orientation: [g.orientation[0], g.orientation[1], g.orientation[2]] as const,
      };
      return [
        g.kind === 'sphere'
          ? { ...frame, kind: 'sphere', radius: g.radius }
          : { ...frame, kind: 'mesh', file: g.file },
      ];
    }),
    floats: floats(model),
    pelvis,
    warnings,
  };
}

/** The muscles' classes with their counts, in order of first use. */
export function muscleClassCounts(model: AnyModel): { name: MuscleClass; count: number }[] {
  const counts = new Map<MuscleClass, number>();
  for (const m of model.muscles) {
    const c = muscleClassOf(m);
    counts.set(c, (counts.get(c) ?? 0) + 1);
  }
  return [...counts].map(([name, count]) => ({ name, count }));
}

/** Density a body's drawn ball takes from its mass (kg/m^3: water, about the body's mean). */
const BALL_DENSITY = 1000;

/** The model's body shapes for the layout: a ball of its mass at its centre of mass (none for a massless body). */
function bodyShapes(model: AnyModel, bodyNames: readonly string[]): SegmentShape[][] {
  const byName = new Map(model.bodies.map((b) => [b.name, b]));
  return bodyNames.map((n) => {
    const b = byName.get(n);
    if (!b || !(b.mass > 0)) return [];
    const radius = Math.cbrt((3 * b.mass) / (4 * Math.PI * BALL_DENSITY));
    return [{ kind: 'ball', center: [b.massCenter[0], b.massCenter[1], b.massCenter[2]], radius }];
  });
}

/** A model simulated in the worker: its ModelSimulation, its muscle lines and its frames. */
export class ModelRun {
  readonly layout: SimLayout;
  readonly info: ModelInfo;
  /** Excitations as last set (muscle order): ModelSimulation holds them but does not give them back. */
  private readonly excitations: Float64Array;
  private readonly poses: Float64Array;
  private readonly q: Float64Array;
  private readonly activations: Float64Array;
  private readonly forces: Float64Array;
  private readonly fiberLengths: Float64Array;
  private readonly lines: MuscleGeometry | null;
  private readonly wrappedLines: WrappedLines;
  /** Each muscle's first point slot in the frame, and one past the last. */
  private readonly slots: readonly number[];
  private readonly index: ReadonlyMap<string, number>;
  private readonly controls = new Map<string, number>();

  private constructor(
    readonly sim: ModelPlant,
    readonly model: AnyModel,
    readonly name: string,
    readonly pelvis: PelvisMode,
    /** Its ContactMeshes' triangle meshes (a restart builds with them again). */
    readonly contactMeshes: ReadonlyMap<string, ContactTriangleMesh>,
    info: ModelInfo,
    layout: SimLayout,
  ) {
    this.info = info;
    this.layout = layout;
    const n = sim.muscleNames.length;
    this.excitations = new Float64Array(n);
    this.index = new Map(sim.muscleNames.map((m, i) => [m, i]));
    this.poses = new Float64Array(7 * sim.bodyNames.length);
    this.q = new Float64Array(sim.coordinateNames.length);
    this.activations = new Float64Array(n);
    this.forces = new Float64Array(n);
    this.fiberLengths = new Float64Array(n);
    this.lines = n === 0 ? null : lineGeometry(sim, model);
    this.wrappedLines = new WrappedLines(model);
    this.slots = [
      ...layout.pointFirst,
      layout.pointFirst.reduce((s, _, i) => s + layout.pointCapacity[i]!, 0),
    ];
  }

  /**
   * Reads the model and builds its simulation, its root held when `pelvis` is fixed and it floats (a model
   * that does not float is simulated as the file says). Anything wrong with the model is a ModelRefusal.
   */
  static async open(
    text: string,
    name: string,
    pelvis: PelvisMode,
    excitations: Readonly<Record<string, number>>,
    create: CreateModelSimulation,
  ): Promise<ModelRun> {
    const any = readModelText(text, name);
    return ModelRun.build(any, name, pelvis, excitations, create);
  }

  static async build(
    any: AnyModel,
    name: string,
    pelvis: PelvisMode,
    excitations: Readonly<Record<string, number>>,
    create: CreateModelSimulation,
    contactMeshes: ReadonlyMap<string, ContactTriangleMesh> = new Map(),
  ): Promise<ModelRun> {
    const label = name === '' ? 'the model' : name;
    const floating = floats(any);
    const warnings: string[] = [];
    let hold: string[] = [];
    if (floating && pelvis === 'fixed') hold = rootCoordinates(any);
    // Free: on the ground (its bodies' contact boxes), its lowest point touching it at the start; on its own
    // contact forces where it has them.
    const ground = floating && pelvis === 'free' && !ownContact(any) ? {} : undefined;
    const known = new Set(
      [...any.muscles, ...(any.actuators ?? []), ...(any.bodyActuators ?? [])].map((a) => a.name),
    );
    const given = Object.fromEntries(Object.entries(excitations).filter(([m]) => known.has(m)));
    let sim: ModelPlant;
    try {
      sim = await create(any, { hold, excitations: given, ground, contactMeshes });
    } catch (e) {
      throw new ModelRefusal(`${label}: ${reasonOf(e)}`);
    }
    const info = modelInfo(any, name, floating ? pelvis : null, warnings);
    const run = new ModelRun(
      sim,
      any,
      name,
      pelvis,
      contactMeshes,
      info,
      layoutOf(sim, any, pelvis, floating),
    );
    for (const [m, u] of Object.entries(given)) {
      const i = run.index.get(m);
      if (i !== undefined) run.excitations[i] = u;
      else run.controls.set(m, u);
    }
    return run;
  }

  /** Every muscle's excitation (unnamed ones 0). */
  setExcitations(excitations: Readonly<Record<string, number>>): void {
    this.excitations.fill(0);
    for (const [m, u] of Object.entries(excitations)) {
      const i = this.index.get(m);
      if (i !== undefined) this.excitations[i] = u;
    }
    this.sim.muscleNames.forEach((m, i) => {
      this.sim.setExcitation(m, this.excitations[i]!);
    });
  }

  /** CoordinateActuators' and body actuators' controls (unnamed ones 0), held within their bounds by ModelSimulation. */
  setControls(controls: Readonly<Record<string, number>>): void {
    this.controls.clear();
    for (const a of this.sim.actuatorNames) {
      const u = controls[a] ?? 0;
      this.sim.setExcitation(a, u);
      if (u !== 0) this.controls.set(a, u);
    }
  }

  /** The controls set, non-zero ones (for a rebuild at t = 0). */
  controlRecord(): Record<string, number> {
    return Object.fromEntries(this.controls);
  }

  /** Excitations by name, non-zero ones (for a rebuild at t = 0). */
  excitationRecord(): Record<string, number> {
    const out: Record<string, number> = {};
    this.sim.muscleNames.forEach((m, i) => {
      if (this.excitations[i]! > 0) out[m] = this.excitations[i]!;
    });
    return out;
  }

  fill(frame: FrameBuffers): void {
    const sim = this.sim;
    sim.bodyTransforms(this.poses);
    frame.bodies.set(this.poses);
    sim.coordinates(this.q);
    frame.coordinates.set(this.q);
    sim.activations(this.activations);
    sim.forces(this.forces);
    sim.fiberLengths(this.fiberLengths);
    const lines = this.lines;
    if (lines) {
      lines.update(this.poses, this.q);
      const paths = lines.paths;
      for (let i = 0; i < this.excitations.length; i++) {
        if (this.wrappedLines.muscles.has(i)) continue;
        // Copied without a subarray view: nothing allocated per frame.
        const from = 3 * paths.first[i]!;
        const to = 3 * this.slots[i]!;
        for (let k = 0; k < 3 * paths.count[i]!; k++) frame.points[to + k] = paths.points[from + k]!;
      }
    }
    const m = frame.muscles;
    for (let i = 0; i < this.excitations.length; i++) {
      const o = MUSCLE_STRIDE * i;
      m[o + M_EXCITATION] = this.excitations[i]!;
      m[o + M_ACTIVATION] = this.activations[i]!;
      m[o + M_FORCE] = this.forces[i]!;
      m[o + M_FIBER_LENGTH] = this.fiberLengths[i]!;
      m[o + M_POINT_COUNT] = lines ? lines.paths.count[i]! : 0;
    }
    this.wrappedLines.update(this.poses, this.q, this.slots, frame.points, m, MUSCLE_STRIDE, M_POINT_COUNT);
    const b = frame.balance;
    b.fill(0);
    b.fill(Number.NaN, B_COM, B_COM + 3);
    b.fill(Number.NaN, B_COP, B_COP + 3);
  }

  free(): void {
    this.sim.free();
  }
}

/**
 * The paths on the simulation's bodies, for the muscle lines of the muscles that do not wrap (each model body on
 * its own engine body); the wrapping ones are drawn by WrappedLines.
 */
function lineGeometry(sim: ModelPlant, model: AnyModel): MuscleGeometry {
  const tree = sim.tree;
  const unwrapped = {
    ...model,
    muscles: model.muscles.map((m) => ((m.wraps?.length ?? 0) > 0 ? { ...m, wraps: undefined } : m)),
  } as Model;
  return new MuscleGeometry(unwrapped, {
    bodies: sim.bodyNames.map((name, b) => ({
      parent: sim.bodyParents[b]!,
      modelBodies: [{ name, offset: IDENTITY_TRANSFORM }],
    })),
    joints: tree.joints.map((j) => ({ child: tree.bodyIndex.get(j.child)! - 1 })),
  });
}

const MODEL_OF_CLASS: Readonly<Record<MuscleClass, LayoutConfig['muscleModel']>> = {
  Thelen2003Muscle: 'thelen',
  Millard2012EquilibriumMuscle: 'millard',
  DeGrooteFregly2016Muscle: 'degroote',
  Schutte1993Muscle_Deprecated: 'schutte',
  RigidTendonMuscle: 'rigidTendon',
};

/**
 * The muscle model of a loaded model's muscles for its layout: their class's when they share one, 'mixed' when
 * they mix (ModelInfo.muscleClasses lists them all); Thelen, OpenSim's, for a model with none.
 */
export function muscleModelOf(model: AnyModel): LayoutConfig['muscleModel'] {
  const classes = muscleClassCounts(model);
  if (classes.length > 1) return 'mixed';
  return classes.length === 0 ? 'thelen' : MODEL_OF_CLASS[classes[0]!.name];
}

function layoutOf(sim: ModelPlant, model: AnyModel, pelvis: PelvisMode, floating: boolean): SimLayout {
  const shapes = bodyShapes(model, sim.bodyNames);
  const capacity = sim.muscleNames.map((_, m) => WrappedLines.capacity(model, m));
  const first = capacity.map((_, m) => capacity.slice(0, m).reduce((s, c) => s + c, 0));
  return {
    dt: sim.dt,
    config: {
      pelvis: floating ? pelvis : 'fixed',
      preset: 'opensim',
      activationDynamics: true,
      muscleModel: muscleModelOf(model),
    },
    bodies: sim.bodyNames.map((name, i) => ({ name, shapes: shapes[i]! })),
    muscles: sim.muscleNames,
    pointFirst: first,
    pointCapacity: capacity,
    coordinates: sim.coordinateNames,
    // The page draws its floor at a height along y: a ground normal to another gravity is not drawn.
    groundHeight: sim.ground !== null && sim.ground.up.y === 1 ? sim.ground.height : null,
  };
}
