// The schema of public/muscles.json: what the converter writes from the .osim and what the app loads.
// Everything is SI (m, kg, N, s, rad) and uses OpenSim's names.
import * as v from 'valibot';
import { PathWrapSchema, WrapObjectSchema } from './path/wrap/types.ts';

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

/** OpenSim Function subclasses the reader knows (gait2392 uses the first three). */
export const FunctionSchema: v.GenericSchema<OsimFunction> = v.variant('type', [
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
  /** OpenSim PiecewiseLinearFunction: straight lines through (x, y), x strictly increasing. */
  v.object({
    type: v.literal('piecewiseLinear'),
    x: v.pipe(
      v.array(finite),
      v.minLength(1),
      v.check((xs) => xs.every((x, i) => i === 0 || x > xs[i - 1]!), 'x must increase strictly'),
    ),
    y: v.pipe(v.array(finite), v.minLength(1)),
  }),
  /** OpenSim PolynomialFunction: coefficients from the highest power down (c[0] x^n + ... + c[n]). */
  v.object({ type: v.literal('polynomial'), coefficients: v.pipe(v.array(finite), v.minLength(1)) }),
  /** OpenSim MultiplierFunction: scale times another function. */
  v.object({
    type: v.literal('multiplier'),
    scale: finite,
    function: v.lazy(() => FunctionSchema),
  }),
]);
export type OsimFunction =
  | { type: 'constant'; value: number }
  | { type: 'linear'; coefficients: [number, number] }
  | { type: 'simmSpline'; x: number[]; y: number[] }
  | { type: 'piecewiseLinear'; x: number[]; y: number[] }
  | { type: 'polynomial'; coefficients: number[] }
  | { type: 'multiplier'; scale: number; function: OsimFunction };

/**
 * Whether a function has one value whatever its argument: a Constant, or a MultiplierFunction of one (OpenSim's
 * scale tool wraps a joint's constant axes so). Such an axis needs no coordinate.
 */
export function isConstantFunction(f: OsimFunction): boolean {
  return f.type === 'constant' || (f.type === 'multiplier' && isConstantFunction(f.function));
}

export const BodySchema = v.object({
  name,
  /** Zero for a massless body (arm26's base, welded to ground). */
  mass: nonNegative,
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

/** A SpatialTransform's six axes in OpenSim's order: the three rotations, then the three translations. */
export const AXIS_NAMES = [
  'rotation1',
  'rotation2',
  'rotation3',
  'translation1',
  'translation2',
  'translation3',
] as const;

export const TransformAxisSchema = v.object({
  name: v.picklist(AXIS_NAMES),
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

/**
 * The joints OpenSim builds on one Simbody mobilizer (PinJoint: MobilizedBody::Pin, ...), their coordinates in
 * the mobilizer's order. How each moves is src/model/kinematics/joint.ts's.
 */
export const MobilizerJointTypes = [
  'WeldJoint',
  'PinJoint',
  'SliderJoint',
  'UniversalJoint',
  'GimbalJoint',
  'BallJoint',
  'PlanarJoint',
  'FreeJoint',
  'EllipsoidJoint',
  'ScapulothoracicJoint',
] as const;
export type MobilizerJointType = (typeof MobilizerJointTypes)[number];

/** How many coordinates each mobilizer joint has (Simbody's mobilities). */
export const MOBILITIES: Readonly<Record<MobilizerJointType, number>> = {
  WeldJoint: 0,
  PinJoint: 1,
  SliderJoint: 1,
  UniversalJoint: 2,
  GimbalJoint: 3,
  BallJoint: 3,
  PlanarJoint: 3,
  FreeJoint: 6,
  EllipsoidJoint: 3,
  ScapulothoracicJoint: 4,
};

export const MobilizerJointSchema = v.pipe(
  v.object({
    name,
    type: v.picklist(MobilizerJointTypes),
    parent: name,
    child: name,
    parentFrame: FrameSchema,
    childFrame: FrameSchema,
    /** The joint's coordinates, in the mobilizer's order (BallJoint: rotations about x, y, z). */
    coordinates: v.array(name),
    /**
     * EllipsoidJoint: radii_x_y_z; ScapulothoracicJoint: thoracic_ellipsoid_radii_x_y_z (m, in the parent frame;
     * src/model/kinematics/surfaceJoint.ts).
     */
    radii: v.optional(v.tuple([positive, positive, positive])),
    /** ScapulothoracicJoint: scapula_winging_axis_origin (m) and scapula_winging_axis_direction (rad). */
    wingingOrigin: v.optional(v.tuple([finite, finite])),
    wingingDirection: v.optional(finite),
  }),
  v.check(
    (j) => j.coordinates.length === MOBILITIES[j.type],
    (issue) => `a ${issue.input.type} has ${MOBILITIES[issue.input.type]} coordinates`,
  ),
  v.check(
    (j) => (j.type !== 'EllipsoidJoint' && j.type !== 'ScapulothoracicJoint') || j.radii !== undefined,
    (issue) => `a ${issue.input.type} needs its ellipsoid's radii`,
  ),
);
export type MobilizerJoint = v.InferOutput<typeof MobilizerJointSchema>;

/** Any joint the reader knows: a CustomJoint, or one of the mobilizer joints. */
export const AnyJointSchema = v.union([JointSchema, MobilizerJointSchema]);
export type AnyJoint = Joint | MobilizerJoint;

export function isCustomJoint(j: AnyJoint): j is Joint {
  return j.type === 'CustomJoint';
}

/** The coordinates a joint's motion takes (a CustomJoint's: those its axes name, in the model's order given). */
export function jointCoordinateNames(j: AnyJoint): string[] {
  if (!isCustomJoint(j)) return [...j.coordinates];
  return [...new Set(j.spatialTransform.flatMap((a) => a.coordinates))];
}

/**
 * OpenSim's CoordinateCouplerConstraint: the dependent coordinate is scaleFactor * f(independent) (the
 * function of one independent coordinate; OpenSim 4.6 CoordinateCouplerConstraint.cpp).
 */
export const CouplerSchema = v.object({
  name,
  independent: name,
  dependent: name,
  function: FunctionSchema,
  scaleFactor: finite,
});
export type Coupler = v.InferOutput<typeof CouplerSchema>;

/**
 * A body constraint: OpenSim's PointConstraint (a point of body1 and one of body2 kept together, Simbody's
 * Constraint::Ball; the points in the bodies' own frames, PointConstraint.cpp) or WeldConstraint (frame1 on
 * body1 and frame2 on body2 kept one, Simbody's Constraint::Weld; WeldConstraint.cpp). Either may close a loop.
 */
export const BodyConstraintSchema = v.variant('kind', [
  v.object({
    kind: v.literal('point'),
    name,
    body1: name,
    point1: Vec3Schema,
    body2: name,
    point2: Vec3Schema,
  }),
  v.object({
    kind: v.literal('weld'),
    name,
    body1: name,
    frame1: FrameSchema,
    body2: name,
    frame2: FrameSchema,
  }),
  v.object({
    kind: v.literal('pointOnLine'),
    name,
    /** The line body, the line through point1 along direction (in its frame; not zero). */
    body1: name,
    point1: Vec3Schema,
    direction: Vec3Schema,
    /** The follower, whose point2 stays on the line. */
    body2: name,
    point2: Vec3Schema,
  }),
  v.object({
    kind: v.literal('distance'),
    name,
    /** point1 on body1 and point2 on body2 kept `distance` apart (m). */
    body1: name,
    point1: Vec3Schema,
    body2: name,
    point2: Vec3Schema,
    distance: positive,
  }),
]);
export type BodyConstraint = v.InferOutput<typeof BodyConstraintSchema>;

/** OpenSim's CoordinateActuator: a generalized force optimalForce * control on its coordinate (N m or N). */
export const CoordinateActuatorSchema = v.object({
  name,
  coordinate: name,
  optimalForce: positive,
  /** Control bounds (absent: unbounded, inf in the file). */
  minControl: v.optional(finite),
  maxControl: v.optional(finite),
});
export type CoordinateActuator = v.InferOutput<typeof CoordinateActuatorSchema>;

/**
 * OpenSim's CoordinateLimitForce, as the file gives it: a rotational coordinate's limits and transition in deg,
 * its stiffnesses in N m/deg and its damping in N m s/deg (a translational one's in m, N/m, N s/m).
 */
export const CoordinateLimitForceSchema = v.object({
  name,
  coordinate: name,
  upperStiffness: positive,
  upperLimit: finite,
  lowerStiffness: positive,
  lowerLimit: finite,
  damping: v.pipe(finite, v.minValue(0)),
  transition: positive,
});
export type CoordinateLimitForce = v.InferOutput<typeof CoordinateLimitForceSchema>;

/**
 * A ContactGeometry of the model's ContactGeometrySet on a body (or the ground): its frame in the body
 * (`location`, then the body-fixed X-Y-Z `orientation`, as OpenSim's getTransform), a ContactSphere's radius; a
 * ContactHalfSpace is the half x > 0 of its frame (Simbody's ContactGeometry::HalfSpace: its face's outward
 * normal -x); a ContactMesh a closed triangle mesh read from its file (src/model/mesh/contactMesh.ts).
 */
export const ContactGeometrySchema = v.variant('kind', [
  v.object({
    kind: v.literal('sphere'),
    name,
    body: name,
    location: Vec3Schema,
    orientation: Vec3Schema,
    radius: positive,
  }),
  v.object({ kind: v.literal('halfSpace'), name, body: name, location: Vec3Schema, orientation: Vec3Schema }),
  /** A ContactMesh: its mesh file as the model names it (found beside the model file, as OpenSim finds it). */
  v.object({
    kind: v.literal('mesh'),
    name,
    body: name,
    location: Vec3Schema,
    orientation: Vec3Schema,
    file: name,
  }),
]);
export type ContactGeometry = v.InferOutput<typeof ContactGeometrySchema>;

/**
 * OpenSim's HuntCrossleyForce, as the file gives it: its contact parameters (the geometry each applies to, the
 * stiffness in N/m^2, a Young's modulus as Simbody's Hertz law takes it, the dissipation in s/m, the friction
 * coefficients, the viscous one in s/m) and the transition velocity (m/s).
 */
export const HuntCrossleyForceSchema = v.object({
  name,
  transitionVelocity: positive,
  parameters: v.array(
    v.object({
      geometry: v.array(name),
      stiffness: nonNegative,
      dissipation: nonNegative,
      staticFriction: nonNegative,
      dynamicFriction: nonNegative,
      viscousFriction: nonNegative,
    }),
  ),
});
export type HuntCrossleyForce = v.InferOutput<typeof HuntCrossleyForceSchema>;

/**
 * OpenSim's ElasticFoundationForce, as the file gives it (the same layout as a HuntCrossleyForce's): its contact
 * parameters (the geometry each applies to; on a ContactMesh the stiffness in N/m^3, a spring per unit area and
 * depth, the dissipation in s/m, the friction coefficients, the viscous one in s/m) and the transition velocity
 * (m/s).
 */
export const ElasticFoundationForceSchema = HuntCrossleyForceSchema;
export type ElasticFoundationForce = v.InferOutput<typeof ElasticFoundationForceSchema>;

/**
 * OpenSim's SmoothSphereHalfSpaceForce (Simbody's SmoothSphereHalfSpaceForce): a ContactSphere on a
 * ContactHalfSpace of the ContactGeometrySet (by name), Hertz and Hunt-Crossley forces and friction made smooth:
 * stiffness (N/m^2), dissipation (s/m), the friction coefficients (viscous in s/m), the transition velocity (m/s),
 * the constant contact force (N) and the Hertz and Hunt-Crossley smoothing (1/m, s/m).
 */
export const SmoothSphereHalfSpaceForceSchema = v.object({
  name,
  sphere: name,
  halfSpace: name,
  stiffness: nonNegative,
  dissipation: nonNegative,
  staticFriction: nonNegative,
  dynamicFriction: nonNegative,
  viscousFriction: nonNegative,
  transitionVelocity: positive,
  constantContactForce: positive,
  hertzSmoothing: positive,
  huntCrossleySmoothing: positive,
});
export type SmoothSphereHalfSpaceForce = v.InferOutput<typeof SmoothSphereHalfSpaceForceSchema>;

/** Wrap objects and path wraps: the wrapping's own types (src/model/path/wrap/types.ts). */
export { type PathWrap, PathWrapSchema, type WrapObject, WrapObjectSchema } from './path/wrap/types.ts';

export const CoordinateSchema = v.object({
  name,
  joint: name,
  motionType: v.picklist(['rotational', 'translational']),
  defaultValue: finite,
  range: RangeSchema,
  clamped: v.boolean(),
  locked: v.boolean(),
  /** is_free_to_satisfy_constraints: no goal when the model is assembled (absent: false). */
  freeToSatisfyConstraints: v.optional(v.literal(true)),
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

/** Properties every muscle class shares (OpenSim's Muscle): SI units, OpenSim's meanings. */
const muscleCommon = {
  name,
  label: name,
  /** Absent for a muscle of a model whose names carry no side (gait2392's all end in _r or _l). */
  side: v.optional(v.picklist(Sides)),
  /** gait2392's functional groups the model lists the muscle in (none for other models' muscles). */
  groups: v.array(v.picklist(MuscleGroups)),
  maxIsometricForce: positive,
  optimalFiberLength: positive,
  tendonSlackLength: positive,
  pennationAngleAtOptimal: v.pipe(finite, v.minValue(0), v.maxValue(Math.PI / 2)),
  /** In optimal fiber lengths per second (OpenSim's max_contraction_velocity). */
  maxContractionVelocity: positive,
};
const unitInterval = v.pipe(finite, v.minValue(0), v.maxValue(1));

/** A Thelen2003Muscle in a model of any muscle class: the muscle above, its class implied (no `model` key). */
export const ThelenMuscleSchema = v.object({
  ...MuscleSchema.entries,
  side: muscleCommon.side,
  groups: muscleCommon.groups,
  model: v.optional(v.literal('Thelen2003Muscle')),
  wraps: v.optional(v.array(PathWrapSchema)),
});
export type ThelenMuscle = v.InferOutput<typeof ThelenMuscleSchema>;

/**
 * A Millard2012EquilibriumMuscle with every property as in the .osim and OpenSim 4.6's defaults where the file is
 * silent (the curves' optional stiffness/curviness properties stay absent when the file leaves them out: OpenSim
 * then fits them, see src/model/muscle/millard/curves.ts).
 */
export const MillardMuscleSchema = v.object({
  model: v.literal('Millard2012EquilibriumMuscle'),
  ...muscleCommon,
  /**
   * 0 is taken where the tendon is rigid (ignore_tendon_compliance: the fiber is the path, as OpenSim 4.6 runs
   * the thoracoscapular shoulder's SerratusAnterior_I); a compliant tendon needs a length (millardTendonCheck).
   */
  tendonSlackLength: nonNegative,
  activationTimeConstant: positive,
  deactivationTimeConstant: positive,
  minimumActivation: unitInterval,
  maximumPennationAngle: v.pipe(finite, v.minValue(0), v.maxValue(Math.PI / 2)),
  fiberDamping: nonNegative,
  defaultActivation: finite,
  ignoreTendonCompliance: v.boolean(),
  ignoreActivationDynamics: v.boolean(),
  activeForceLengthCurve: v.object({
    minNormActiveFiberLength: nonNegative,
    transitionNormFiberLength: positive,
    maxNormActiveFiberLength: positive,
    shallowAscendingSlope: nonNegative,
    minimumValue: nonNegative,
  }),
  forceVelocityCurve: v.object({
    concentricSlopeAtVmax: nonNegative,
    concentricSlopeNearVmax: positive,
    isometricSlope: positive,
    eccentricSlopeAtVmax: nonNegative,
    eccentricSlopeNearVmax: positive,
    maxEccentricVelocityForceMultiplier: positive,
    concentricCurviness: unitInterval,
    eccentricCurviness: unitInterval,
  }),
  fiberForceLengthCurve: v.object({
    strainAtZeroForce: finite,
    strainAtOneNormForce: finite,
    stiffnessAtLowForce: v.optional(positive),
    stiffnessAtOneNormForce: v.optional(positive),
    curviness: v.optional(unitInterval),
  }),
  tendonForceLengthCurve: v.object({
    strainAtOneNormForce: positive,
    stiffnessAtOneNormForce: v.optional(positive),
    normForceAtToeEnd: v.optional(positive),
    curviness: v.optional(unitInterval),
  }),
  path: v.pipe(v.array(PathPointSchema), v.minLength(2)),
  wraps: v.optional(v.array(PathWrapSchema)),
});
export type MillardMuscle = v.InferOutput<typeof MillardMuscleSchema>;

/** A DeGrooteFregly2016Muscle, every property as in the .osim and OpenSim 4.6's defaults where the file is silent. */
export const DeGrooteMuscleSchema = v.object({
  model: v.literal('DeGrooteFregly2016Muscle'),
  ...muscleCommon,
  activationTimeConstant: positive,
  deactivationTimeConstant: positive,
  defaultActivation: positive,
  defaultNormalizedTendonForce: v.pipe(finite, v.minValue(0), v.maxValue(5)),
  activeForceWidthScale: v.pipe(finite, v.minValue(1)),
  fiberDamping: nonNegative,
  ignorePassiveFiberForce: v.boolean(),
  passiveFiberStrainAtOneNormForce: positive,
  tendonStrainAtOneNormForce: positive,
  tendonComplianceDynamicsMode: v.picklist(['explicit', 'implicit']),
  activationDynamicsSmoothing: positive,
  ignoreTendonCompliance: v.boolean(),
  ignoreActivationDynamics: v.boolean(),
  /** The excitation bounds (min_control/max_control, Muscle's defaults 0 and 1); absent means unbounded (inf in the file). */
  minControl: v.optional(finite),
  maxControl: v.optional(finite),
  path: v.pipe(v.array(PathPointSchema), v.minLength(2)),
  wraps: v.optional(v.array(PathWrapSchema)),
});
export type DeGrooteMuscle = v.InferOutput<typeof DeGrooteMuscleSchema>;

/**
 * A Schutte1993Muscle_Deprecated (a file's Schutte1993Muscle too, as OpenSim 4.x reads it), every property as in the
 * .osim and OpenSim 4.6's defaults where the file is silent; its curves are the file's functions.
 */
export const SchutteMuscleSchema = v.object({
  model: v.literal('Schutte1993Muscle_Deprecated'),
  ...muscleCommon,
  /**
   * In optimal fiber lengths per second; Schutte's equations do not use it, so OpenSim 4.6 loads a 0 too
   * (opensim-core's PushUpToesOnGroundWithMuscles.osim has it): only the reported normalized fiber velocity needs it.
   */
  maxContractionVelocity: nonNegative,
  /** s: the model's equations run in time over time_scale. */
  timeScale: positive,
  activation1: finite,
  activation2: positive,
  damping: positive,
  /** Normalized tendon force over tendon strain. */
  tendonForceLengthCurve: FunctionSchema,
  /** Over L_CE / L_opt. */
  activeForceLengthCurve: FunctionSchema,
  /** Over L_CE / L_opt; absent where the file leaves it at its default: OpenSim then uses its exponential. */
  passiveForceLengthCurve: v.optional(FunctionSchema),
  /** The excitation bounds (min_control/max_control, Muscle's defaults 0 and 1); absent means unbounded. */
  minControl: v.optional(finite),
  maxControl: v.optional(finite),
  path: v.pipe(v.array(PathPointSchema), v.minLength(2)),
  wraps: v.optional(v.array(PathWrapSchema)),
});
export type SchutteMuscle = v.InferOutput<typeof SchutteMuscleSchema>;

/** A RigidTendonMuscle, its curves as in the .osim or OpenSim 4.6's defaults (RigidTendonMuscle.cpp). */
export const RigidTendonMuscleSchema = v.object({
  model: v.literal('RigidTendonMuscle'),
  ...muscleCommon,
  /** Over L_CE / L_opt. */
  activeForceLengthCurve: FunctionSchema,
  passiveForceLengthCurve: FunctionSchema,
  /** Over the MTU's lengthening speed / (v_max L_opt). */
  forceVelocityCurve: FunctionSchema,
  /** The excitation bounds (min_control/max_control, Muscle's defaults 0 and 1); absent means unbounded. */
  minControl: v.optional(finite),
  maxControl: v.optional(finite),
  path: v.pipe(v.array(PathPointSchema), v.minLength(2)),
  wraps: v.optional(v.array(PathWrapSchema)),
});
export type RigidTendonMuscle = v.InferOutput<typeof RigidTendonMuscleSchema>;

/** A muscle of any class the reader knows, told apart by `model` (absent: Thelen2003Muscle). */
export const AnyMuscleSchema = v.variant('model', [
  ThelenMuscleSchema,
  MillardMuscleSchema,
  DeGrooteMuscleSchema,
  SchutteMuscleSchema,
  RigidTendonMuscleSchema,
]);
export type AnyMuscle = v.InferOutput<typeof AnyMuscleSchema>;
export type MuscleClass =
  | 'Thelen2003Muscle'
  | 'Millard2012EquilibriumMuscle'
  | 'DeGrooteFregly2016Muscle'
  | 'Schutte1993Muscle_Deprecated'
  | 'RigidTendonMuscle';

/**
 * OpenSim's PointToPointSpring (Simbody's Force::TwoPointLinearSpring): a linear spring between a point on each of
 * two bodies (or the ground), its force stiffness * (distance - restLength) along the line between them.
 */
export const PointToPointSpringSchema = v.object({
  name,
  body1: name,
  body2: name,
  /** The points in their bodies' frames. */
  point1: Vec3Schema,
  point2: Vec3Schema,
  /** N/m. */
  stiffness: finite,
  /** m. */
  restLength: finite,
});
export type PointToPointSpring = v.InferOutput<typeof PointToPointSpringSchema>;

/**
 * OpenSim's BushingForce (Simbody's Force::LinearBushing): six linear springs and dampers between a frame on each
 * of two bodies, on the second frame's body-fixed X-Y-Z angles and translation in the first. Stiffness in N m/rad
 * and N/m, damping in N m s/rad and N s/m, as [x, y, z].
 */
export const BushingForceSchema = v.object({
  name,
  body1: name,
  frame1: FrameSchema,
  body2: name,
  frame2: FrameSchema,
  rotationalStiffness: v.tuple([nonNegative, nonNegative, nonNegative]),
  translationalStiffness: v.tuple([nonNegative, nonNegative, nonNegative]),
  rotationalDamping: v.tuple([nonNegative, nonNegative, nonNegative]),
  translationalDamping: v.tuple([nonNegative, nonNegative, nonNegative]),
});
export type BushingForce = v.InferOutput<typeof BushingForceSchema>;

/** Three functions of time, the x, y and z measure numbers of a vector (an OpenSim FunctionSet of three). */
export const TimeVectorSchema = v.tuple([FunctionSchema, FunctionSchema, FunctionSchema]);
export type TimeVector = v.InferOutput<typeof TimeVectorSchema>;

/**
 * OpenSim's PrescribedForce: a force (at a point) and a torque, each three functions of time, on one frame of a
 * body (its offset `frame` there). The force and torque are in ground (`forceIsGlobal`, OpenSim's default) or in
 * the frame; the point in the frame (the default) or in ground (`pointIsGlobal`), the frame's origin without point
 * functions. Without force functions it applies no force, without torque functions no torque.
 */
export const PrescribedForceSchema = v.object({
  name,
  body: name,
  frame: FrameSchema,
  force: v.optional(TimeVectorSchema),
  point: v.optional(TimeVectorSchema),
  torque: v.optional(TimeVectorSchema),
  forceIsGlobal: v.boolean(),
  pointIsGlobal: v.boolean(),
});
export type PrescribedForce = v.InferOutput<typeof PrescribedForceSchema>;

/** Control bounds of an actuator (absent: unbounded, inf in the file). */
const controlBounds = { minControl: v.optional(finite), maxControl: v.optional(finite) };

/**
 * A body actuator: an actuator whose force, optimalForce * control (N), acts on bodies rather than on a
 * coordinate. OpenSim's PointActuator (`point`: along `direction`, made unit, at `point` of `body`; each in the
 * body's frame or, `forceIsGlobal` / `pointIsGlobal`, in ground) and PointToPointActuator or PistonActuator
 * (`twoPoints`: along the line from pointB on bodyB to pointA on bodyA, pulling A away from B for a positive
 * control, -force on B; the points in their bodies' frames or, `pointsAreGlobal`, in ground; a ControllableSpring
 * likewise, its control a stiffness of its `restLength`); and TorqueActuator
 * (`torque`: a torque optimalForce * control (N m) about `axis`, made unit, on bodyA and its negative on bodyB,
 * the axis in ground or, `torqueIsGlobal` false, in bodyA's frame).
 */
export const BodyActuatorSchema = v.variant('kind', [
  v.object({
    kind: v.literal('point'),
    name,
    body: name,
    point: Vec3Schema,
    pointIsGlobal: v.boolean(),
    direction: v.pipe(
      Vec3Schema,
      v.check((d) => d.some((x) => x !== 0), 'a zero direction has no unit vector'),
    ),
    forceIsGlobal: v.boolean(),
    optimalForce: positive,
    ...controlBounds,
  }),
  v.object({
    kind: v.literal('twoPoints'),
    /** The OpenSim class, for messages and labels. */
    className: v.picklist(['PointToPointActuator', 'PistonActuator', 'ControllableSpring']),
    /**
     * A ControllableSpring's rest length (m): its tension is then optimalForce * control (a stiffness, N/m) times
     * restLength - the points' distance.
     */
    restLength: v.optional(finite),
    name,
    bodyA: name,
    pointA: Vec3Schema,
    bodyB: name,
    pointB: Vec3Schema,
    pointsAreGlobal: v.boolean(),
    optimalForce: positive,
    ...controlBounds,
  }),
  v.object({
    kind: v.literal('torque'),
    name,
    bodyA: name,
    bodyB: name,
    axis: v.pipe(
      Vec3Schema,
      v.check((d) => d.some((x) => x !== 0), 'a zero axis has no unit vector'),
    ),
    torqueIsGlobal: v.boolean(),
    optimalForce: positive,
    ...controlBounds,
  }),
]);
export type BodyActuator = v.InferOutput<typeof BodyActuatorSchema>;

/** A body actuator's OpenSim class. */
export function bodyActuatorClass(a: BodyActuator): string {
  return a.kind === 'point' ? 'PointActuator' : a.kind === 'torque' ? 'TorqueActuator' : a.className;
}

/**
 * A path force: a force along a GeometryPath (its points and wraps, as a muscle's) that is no muscle. OpenSim's
 * Ligament (tension pcsaForce * forceLengthCurve(length / restingLength) when longer than restingLength) or
 * PathSpring (tension stiffness * stretch * (1 + dissipation * lengthening speed), stretch = length -
 * restingLength when positive).
 */
export const PathForceSchema = v.variant('kind', [
  v.object({
    kind: v.literal('Ligament'),
    name,
    path: v.pipe(v.array(PathPointSchema), v.minLength(2)),
    wraps: v.optional(v.array(PathWrapSchema)),
    /** m. */
    restingLength: positive,
    /** N. */
    pcsaForce: finite,
    forceLengthCurve: FunctionSchema,
  }),
  v.object({
    kind: v.literal('PathSpring'),
    name,
    path: v.pipe(v.array(PathPointSchema), v.minLength(2)),
    wraps: v.optional(v.array(PathWrapSchema)),
    /** m. */
    restingLength: nonNegative,
    /** N/m. */
    stiffness: nonNegative,
    /** s/m. */
    dissipation: nonNegative,
  }),
]);
export type PathForce = v.InferOutput<typeof PathForceSchema>;

/** The OpenSim class of a muscle. */
export function muscleClassOf(m: AnyMuscle): MuscleClass {
  return m.model ?? 'Thelen2003Muscle';
}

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

/**
 * Any OpenSim 4 model the reader knows: muscles of any class, every joint type, couplers, coordinate actuators
 * and wrap objects (ModelSchema is gait2392's kind, the model the app loads today: CustomJoints, Thelen muscles).
 */
export const AnyModelSchema = v.object({
  ...ModelSchema.entries,
  joints: v.pipe(v.array(AnyJointSchema), v.minLength(1)),
  /** A model of CoordinateActuators alone has no muscle. */
  muscles: v.array(AnyMuscleSchema),
  constraints: v.optional(v.array(CouplerSchema)),
  bodyConstraints: v.optional(v.array(BodyConstraintSchema)),
  actuators: v.optional(v.array(CoordinateActuatorSchema)),
  limitForces: v.optional(v.array(CoordinateLimitForceSchema)),
  contactGeometry: v.optional(v.array(ContactGeometrySchema)),
  contactForces: v.optional(v.array(HuntCrossleyForceSchema)),
  smoothContacts: v.optional(v.array(SmoothSphereHalfSpaceForceSchema)),
  elasticForces: v.optional(v.array(ElasticFoundationForceSchema)),
  springs: v.optional(v.array(PointToPointSpringSchema)),
  bushings: v.optional(v.array(BushingForceSchema)),
  pathForces: v.optional(v.array(PathForceSchema)),
  prescribedForces: v.optional(v.array(PrescribedForceSchema)),
  bodyActuators: v.optional(v.array(BodyActuatorSchema)),
  wrapObjects: v.optional(v.array(WrapObjectSchema)),
});
export type AnyModel = v.InferOutput<typeof AnyModelSchema>;

/**
 * Whether the model is a Model as the app loads it: every muscle a Thelen2003Muscle without wraps, every joint a
 * CustomJoint, no coupler, actuator or wrap object.
 */
export function isThelenModel(m: AnyModel): m is Model {
  return (
    m.muscles.length > 0 &&
    m.muscles.every(
      (x) =>
        muscleClassOf(x) === 'Thelen2003Muscle' &&
        !(x.wraps && x.wraps.length > 0) &&
        x.side !== undefined &&
        x.groups.length > 0,
    ) &&
    m.joints.every(isCustomJoint) &&
    !m.constraints?.length &&
    !m.bodyConstraints?.length &&
    !m.actuators?.length &&
    !m.limitForces?.length &&
    !m.contactForces?.length &&
    !m.smoothContacts?.length &&
    !m.elasticForces?.length &&
    !m.springs?.length &&
    !m.bushings?.length &&
    !m.pathForces?.length &&
    !m.prescribedForces?.length &&
    !m.bodyActuators?.length &&
    !m.wrapObjects?.length
  );
}
