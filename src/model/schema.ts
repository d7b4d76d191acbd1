// The schema of public/muscles.json: what the converter writes from the .osim and what the app loads.
// Everything is SI (m, kg, N, s, rad) and uses OpenSim's names.
import * as v from 'valibot';

const finite = v.pipe(v.number(), v.finite());
const positive = v.pipe(v.number(), v.finite(), v.gtValue(0));
const nonNegative = v.pipe(v.number(), v.finite(), v.minValue(0));
const name = v.pipe(v.string(), v.minLength(1));

export const Vec3Schema = v.tuple([finite, finite, finite]);

/** [min, max] with min <= max. */
export const RangeSchema = v.pipe(
  v.tuple([finite, finite]),
  v.check(([lo, hi]) => lo <= hi, 'range minimum exceeds its maximum'),
);

/** OpenSim Function subclasses used by gait2392. */
export const FunctionSchema = v.variant('type', [
  v.object({ type: v.literal('constant'), value: finite }),
  /** OpenSim LinearFunction: f(x) = coefficients[0] * x + coefficients[1]. */
  v.object({ type: v.literal('linear'), coefficients: v.tuple([finite, finite]) }),
  /** OpenSim SimmSpline: natural-end cubic spline through (x, y), x strictly increasing. */
  v.object({
    type: v.literal('simmSpline'),
    x: v.pipe(
      v.array(finite),
      v.minLength(2),
      v.check((xs) => xs.every((x, i) => i === 0 || x > xs[i - 1]!), 'spline x must increase strictly'),
    ),
    y: v.pipe(v.array(finite), v.minLength(2)),
  }),
]);
export type OsimFunction = v.InferOutput<typeof FunctionSchema>;

export const BodySchema = v.object({
  name,
  mass: positive,
  /** Centre of mass in the body frame. */
  massCenter: Vec3Schema,
  /** [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] about the centre of mass, in the body frame (OpenSim's order). */
  inertia: v.tuple([nonNegative, nonNegative, nonNegative, finite, finite, finite]),
});
export type Body = v.InferOutput<typeof BodySchema>;

/** A PhysicalOffsetFrame: translation and body-fixed X-Y-Z rotation sequence in its body. */
export const FrameSchema = v.object({
  translation: Vec3Schema,
  orientation: Vec3Schema,
});
export type Frame = v.InferOutput<typeof FrameSchema>;

export const TransformAxisSchema = v.object({
  /** rotation1..3, translation1..3 */
  name: v.picklist(['rotation1', 'rotation2', 'rotation3', 'translation1', 'translation2', 'translation3']),
  axis: Vec3Schema,
  /** Coordinates the function takes (none for a constant axis; gait2392 never has more than one). */
  coordinates: v.array(name),
  function: FunctionSchema,
});
export type TransformAxis = v.InferOutput<typeof TransformAxisSchema>;

export const JointSchema = v.object({
  name,
  type: v.literal('CustomJoint'),
  /** Parent body name, or "ground". */
  parent: name,
  child: name,
  parentFrame: FrameSchema,
  childFrame: FrameSchema,
  /** Six axes in OpenSim's order: three rotations (applied in sequence), then three translations. */
  spatialTransform: v.pipe(v.array(TransformAxisSchema), v.length(6)),
});
export type Joint = v.InferOutput<typeof JointSchema>;

export const CoordinateSchema = v.object({
  name,
  joint: name,
  motionType: v.picklist(['rotational', 'translational']),
  defaultValue: finite,
  range: RangeSchema,
  clamped: v.boolean(),
  locked: v.boolean(),
});
export type Coordinate = v.InferOutput<typeof CoordinateSchema>;

export const MovingAxisSchema = v.object({ coordinate: name, function: FunctionSchema });

export const PathPointSchema = v.variant('type', [
  v.object({ type: v.literal('fixed'), name, body: name, location: Vec3Schema }),
  /** ConditionalPathPoint: part of the path only while `coordinate` lies within `range` (inclusive). */
  v.object({
    type: v.literal('conditional'),
    name,
    body: name,
    location: Vec3Schema,
    coordinate: name,
    range: RangeSchema,
  }),
  /** MovingPathPoint: each location component is a function of a coordinate. */
  v.object({
    type: v.literal('moving'),
    name,
    body: name,
    x: MovingAxisSchema,
    y: MovingAxisSchema,
    z: MovingAxisSchema,
  }),
]);
export type PathPoint = v.InferOutput<typeof PathPointSchema>;

export const Sides = ['r', 'l'] as const;
export type Side = (typeof Sides)[number];

/** Functional groups, from gait2392's ForceSet ObjectGroups (R_hip_flex -> hip_flexor, ...). */
export const MuscleGroups = [
  'hip_flexor',
  'hip_extensor',
  'hip_abductor',
  'hip_adductor',
  'hip_internal_rotator',
  'hip_external_rotator',
  'knee_flexor',
  'knee_extensor',
  'ankle_plantarflexor',
  'ankle_dorsiflexor',
  'ankle_invertor',
  'ankle_evertor',
  'back_extensor',
  'back_flexor',
  'back_lateral_bender',
  'back_rotator',
] as const;
export type MuscleGroup = (typeof MuscleGroups)[number];

/** A Thelen2003Muscle with every property as in the .osim (and OpenSim 4.6's defaults where the file is silent). */
export const MuscleSchema = v.object({
  name,
  /** Readable label for the UI, e.g. "Sartorius (R)". */
  label: name,
  side: v.picklist(Sides),
  /** Every functional group the model lists the muscle in; the first is the one the UI files it under. */
  groups: v.pipe(v.array(v.picklist(MuscleGroups)), v.minLength(1)),
  maxIsometricForce: positive,
  optimalFiberLength: positive,
  tendonSlackLength: positive,
  pennationAngleAtOptimal: v.pipe(finite, v.minValue(0), v.maxValue(Math.PI / 2)),
  /** In optimal fiber lengths per second (OpenSim's max_contraction_velocity). */
  maxContractionVelocity: positive,
  fmaxTendonStrain: positive,
  fmaxMuscleStrain: positive,
  kShapeActive: positive,
  kShapePassive: positive,
  af: positive,
  flen: positive,
  fvLinearExtrapThreshold: positive,
  maximumPennationAngle: v.pipe(finite, v.minValue(0), v.maxValue(Math.PI / 2)),
  minimumActivation: v.pipe(finite, v.minValue(0), v.maxValue(1)),
  activationTimeConstant: positive,
  deactivationTimeConstant: positive,
  path: v.pipe(v.array(PathPointSchema), v.minLength(2)),
});
export type Muscle = v.InferOutput<typeof MuscleSchema>;

export const ModelSchema = v.object({
  format: v.literal('musclepose-model'),
  version: v.literal(1),
  source: v.object({ file: name, modelName: name }),
  credits: name,
  publications: v.string(),
  license: name,
  gravity: Vec3Schema,
  bodies: v.pipe(v.array(BodySchema), v.minLength(1)),
  joints: v.pipe(v.array(JointSchema), v.minLength(1)),
  coordinates: v.pipe(v.array(CoordinateSchema), v.minLength(1)),
  muscles: v.pipe(v.array(MuscleSchema), v.minLength(1)),
});
export type Model = v.InferOutput<typeof ModelSchema>;
