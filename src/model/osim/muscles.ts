// The ForceSet: muscle elements (Thelen2003Muscle, Millard2012EquilibriumMuscle, DeGrooteFregly2016Muscle) with
// their GeometryPath points and wraps, CoordinateActuators, CoordinateLimitForces, HuntCrossleyForces and
// SmoothSphereHalfSpaceForces (contact.ts),
// Ligaments and PathSprings on their GeometryPaths, PointToPointSprings, BushingForces and PrescribedForces
// (forces.ts), PointActuators, PointToPointActuators and PistonActuators (actuators.ts). Any other
// force changes the dynamics and is refused by name, unless its appliesForce is false.

import { DEGROOTE_DEFAULTS } from '../muscle/degroote/params.ts';
import {
  ACTIVE_FORCE_LENGTH_DEFAULTS,
  FIBER_FORCE_LENGTH_DEFAULTS,
  FORCE_VELOCITY_DEFAULTS,
  TENDON_FORCE_LENGTH_DEFAULTS,
} from '../muscle/millard/curves.ts';
import { MILLARD_DEFAULTS, MUSCLE_DEFAULTS } from '../muscle/millard/params.ts';
import { OPENSIM_DEFAULTS } from '../muscle/params.ts';
import {
  RIGID_TENDON_ACTIVE_CURVE,
  RIGID_TENDON_FORCE_VELOCITY_CURVE,
  RIGID_TENDON_PASSIVE_CURVE,
} from '../muscle/rigidTendon/params.ts';
import { SCHUTTE_ACTIVE_CURVE, SCHUTTE_DEFAULTS, SCHUTTE_TENDON_CURVE } from '../muscle/schutte/params.ts';
import type {
  AnyMuscle,
  BodyActuator,
  BushingForce,
  CoordinateActuator,
  CoordinateLimitForce,
  DeGrooteMuscle,
  ElasticFoundationForce,
  HuntCrossleyForce,
  MillardMuscle,
  MuscleGroup,
  OsimFunction,
  PathForce,
  PathPoint,
  PathWrap,
  PointToPointSpring,
  PrescribedForce,
  RigidTendonMuscle,
  SchutteMuscle,
  SmoothSphereHalfSpaceForce,
  ThelenMuscle,
} from '../schema.ts';
import { BODY_ACTUATOR_TAGS, readBodyActuator } from './actuators.ts';
import {
  readElasticFoundationForce,
  readHuntCrossleyForce,
  readSmoothSphereHalfSpaceForce,
} from './contact.ts';
import { coordinateName } from './coordinateNames.ts';
import { type FrameOf, readBushingForce, readPointToPointSpring, readPrescribedForce } from './forces.ts';
import { FUNCTION_TAGS, readFunction, readFunctionIn } from './functions.ts';
import { describeMuscle } from './labels.ts';
import { readPathWraps } from './wrap.ts';
import {
  bool,
  child,
  definedOnly,
  lastSegment,
  nameOf,
  number,
  OsimError,
  optChild,
  optControl,
  optNumber,
  pair,
  path,
  text,
  vec3,
  type XmlNode,
} from './xml.ts';

// Properties gait2392 leaves out take OpenSim's defaults (OPENSIM_DEFAULTS; the same values OpenSim 4.6 itself
// reports: Thelen2003Muscle().get_fv_linear_extrap_threshold(), get_maximum_pennation_angle(),
// get_minimum_activation()).
const { fvLinearExtrapThreshold, maximumPennationAngle, minimumActivation } = OPENSIM_DEFAULTS;

/**
 * Thelen2003Muscle's other defaults, for files that leave them out (gait2392 sets them all): OpenSim 4.6's
 * Thelen2003Muscle() reports these (get_FmaxTendonStrain() etc., read with its Python package).
 */
const THELEN_DEFAULTS = {
  FmaxTendonStrain: 0.04,
  FmaxMuscleStrain: 0.6,
  KshapeActive: 0.45,
  KshapePassive: 5,
  Af: 0.25,
  Flen: 1.4,
  activation_time_constant: 0.015,
  deactivation_time_constant: 0.05,
} as const;

function thelen(m: XmlNode, tag: keyof typeof THELEN_DEFAULTS): number {
  return optNumber(m, tag) ?? THELEN_DEFAULTS[tag];
}

const READERS: Record<string, (m: XmlNode, groups: MuscleGroup[]) => AnyMuscle> = {
  Thelen2003Muscle: readMuscle,
  Millard2012EquilibriumMuscle: readMillard,
  DeGrooteFregly2016Muscle: readDeGroote,
  Schutte1993Muscle_Deprecated: readSchutte,
  // OpenSim 4.x reads a file's Schutte1993Muscle as Schutte1993Muscle_Deprecated (RegisterTypes_osimActuators.cpp).
  Schutte1993Muscle: readSchutte,
  RigidTendonMuscle: readRigidTendon,
};

/**
 * Every muscle and CoordinateActuator in the ForceSet, in file order; `groups` maps muscle name -> model groups.
 * Any other force is an error naming it; a force whose appliesForce is false, of any kind, is read past.
 */
export function readForces(
  forceSet: XmlNode,
  groups: Map<string, MuscleGroup[]>,
  /** The ContactGeometrySet's geometry of kinds not simulated, by name (contact.ts). */
  unsupportedGeometry: ReadonlyMap<string, string> = new Map(),
  /** Resolves a force's frame socket to its body and offset (parse.ts socketFrame); bodies only by default. */
  frameOf: FrameOf = (n, socket) => ({
    body: lastSegment(text(n, socket)),
    frame: { translation: [0, 0, 0], orientation: [0, 0, 0] },
  }),
  /** The model's bodies (BodySet), which PrescribedForces and body actuators must name; any name by default. */
  bodies?: ReadonlySet<string>,
): {
  muscles: AnyMuscle[];
  actuators: CoordinateActuator[];
  limitForces: CoordinateLimitForce[];
  contactForces: HuntCrossleyForce[];
  elasticForces: ElasticFoundationForce[];
  smoothContacts: SmoothSphereHalfSpaceForce[];
  springs: PointToPointSpring[];
  bushings: BushingForce[];
  pathForces: PathForce[];
  prescribedForces: PrescribedForce[];
  bodyActuators: BodyActuator[];
} {
  const objects = optChild(forceSet, 'objects')?.children ?? [];
  const muscles: AnyMuscle[] = [];
  const actuators: CoordinateActuator[] = [];
  const limitForces: CoordinateLimitForce[] = [];
  const contactForces: HuntCrossleyForce[] = [];
  const elasticForces: ElasticFoundationForce[] = [];
  const smoothContacts: SmoothSphereHalfSpaceForce[] = [];
  const springs: PointToPointSpring[] = [];
  const bushings: BushingForce[] = [];
  const pathForces: PathForce[] = [];
  const prescribedForces: PrescribedForce[] = [];
  const bodyActuators: BodyActuator[] = [];
  const anyBody = { has: (b: string) => b !== 'ground' } as ReadonlySet<string>;
  const inBodySet = bodies ?? anyBody;
  const orGround = { has: (b: string) => b === 'ground' || inBodySet.has(b) } as ReadonlySet<string>;
  for (const f of objects) {
    // A force whose appliesForce is false (a muscle too) adds nothing to the dynamics.
    if (optChild(f, 'appliesForce') && !bool(f, 'appliesForce')) continue;
    if (Object.hasOwn(READERS, f.tag)) muscles.push(READERS[f.tag]!(f, groups.get(nameOf(f)) ?? []));
    else if (f.tag === 'CoordinateActuator') actuators.push(readCoordinateActuator(f));
    else if (f.tag === 'CoordinateLimitForce') limitForces.push(readCoordinateLimitForce(f));
    else if (f.tag === 'HuntCrossleyForce') contactForces.push(readHuntCrossleyForce(f, unsupportedGeometry));
    else if (f.tag === 'ElasticFoundationForce')
      elasticForces.push(readElasticFoundationForce(f, unsupportedGeometry));
    else if (f.tag === 'SmoothSphereHalfSpaceForce')
      smoothContacts.push(readSmoothSphereHalfSpaceForce(f, unsupportedGeometry));
    else if (f.tag === 'PointToPointSpring') springs.push(readPointToPointSpring(f, frameOf));
    else if (f.tag === 'BushingForce') bushings.push(readBushingForce(f, frameOf));
    else if (f.tag === 'Ligament') pathForces.push(readLigament(f));
    else if (f.tag === 'PathSpring') pathForces.push(readPathSpring(f));
    else if (f.tag === 'PrescribedForce') prescribedForces.push(readPrescribedForce(f, frameOf, orGround));
    else if (BODY_ACTUATOR_TAGS.includes(f.tag)) bodyActuators.push(readBodyActuator(f, frameOf, inBodySet));
    else throw new OsimError(`${f.where}: ${f.tag} '${f.attrs.name ?? ''}' is not supported`);
  }
  return {
    muscles,
    actuators,
    limitForces,
    contactForces,
    elasticForces,
    smoothContacts,
    springs,
    bushings,
    pathForces,
    prescribedForces,
    bodyActuators,
  };
}

/**
 * CoordinateLimitForce: its coordinate and the file's limits, stiffnesses, damping and transition (deg for a
 * rotational coordinate: src/model/force/coordinateLimit.ts converts), OpenSim 4.6's defaults for those it leaves
 * out (CoordinateLimitForce::constructProperties).
 */
function readCoordinateLimitForce(f: XmlNode): CoordinateLimitForce {
  const coordinate = optChild(f, 'coordinate')?.text ?? '';
  if (coordinate === '') throw new OsimError(`${f.where}: missing <coordinate>`);
  return {
    name: nameOf(f),
    coordinate: coordinateName(coordinate),
    upperStiffness: optNumber(f, 'upper_stiffness') ?? 1,
    upperLimit: optNumber(f, 'upper_limit') ?? 0,
    lowerStiffness: optNumber(f, 'lower_stiffness') ?? 1,
    lowerLimit: optNumber(f, 'lower_limit') ?? 0,
    damping: optNumber(f, 'damping') ?? 0.001,
    transition: optNumber(f, 'transition') ?? 0.1,
  };
}

/**
 * OpenSim 4.6's default Ligament force-length curve (Ligament::constructProperties): a SimmSpline of the force
 * in pcsa_force over the length in resting lengths.
 */
const LIGAMENT_CURVE: OsimFunction = {
  type: 'simmSpline',
  x: [-5, 0.998, 0.999, 1, 1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.601, 1.602, 5],
  y: [0, 0, 0, 0, 0.035, 0.12, 0.26, 0.55, 1.17, 2, 2, 2, 2],
};

/**
 * Ligament (OpenSim Ligament.cpp): its GeometryPath, resting_length (must be > 0), pcsa_force (default 0) and
 * force_length_curve (the function element named so, or inside <force_length_curve>; OpenSim's default curve when
 * absent). A curve of a kind not computed here is refused naming the ligament.
 */
function readLigament(f: XmlNode): PathForce {
  const wrapped = optChild(f, 'force_length_curve');
  const curve = wrapped
    ? wrapped.children[0]
    : f.children.find((c) => c.attrs.name === 'force_length_curve' && c.tag !== 'GeometryPath');
  if (wrapped && !curve) throw new OsimError(`${wrapped.where}: Ligament '${nameOf(f)}' has an empty curve`);
  if (curve && !FUNCTION_TAGS.includes(curve.tag)) {
    throw new OsimError(
      `${curve.where}: Ligament '${nameOf(f)}': force_length_curve <${curve.tag}> is not supported`,
    );
  }
  return {
    kind: 'Ligament',
    name: nameOf(f),
    path: readPath(f),
    ...wrapsOf(f),
    restingLength: optNumber(f, 'resting_length') ?? 0,
    pcsaForce: optNumber(f, 'pcsa_force') ?? 0,
    forceLengthCurve: curve ? readFunction(curve) : LIGAMENT_CURVE,
  };
}

/**
 * PathSpring (OpenSim PathSpring.cpp): its GeometryPath, resting_length, stiffness and dissipation, all required
 * (OpenSim's defaults are NaN, which it refuses).
 */
function readPathSpring(f: XmlNode): PathForce {
  return {
    kind: 'PathSpring',
    name: nameOf(f),
    path: readPath(f),
    ...wrapsOf(f),
    restingLength: number(f, 'resting_length'),
    stiffness: number(f, 'stiffness'),
    dissipation: number(f, 'dissipation'),
  };
}

/** CoordinateActuator: optimal_force (OpenSim 4.6 default 1) and its coordinate; its control bounds. */
function readCoordinateActuator(a: XmlNode): CoordinateActuator {
  const coordinate = optChild(a, 'coordinate')?.text ?? '';
  if (coordinate === '') throw new OsimError(`${a.where}: missing <coordinate>`);
  // Actuator's control bounds are unbounded by default (absent here, like an infinite one in the file).
  const minControl = optChild(a, 'min_control') ? optControl(a, 'min_control', 0) : undefined;
  const maxControl = optChild(a, 'max_control') ? optControl(a, 'max_control', 0) : undefined;
  return {
    name: nameOf(a),
    coordinate: coordinateName(coordinate),
    optimalForce: optNumber(a, 'optimal_force') ?? 1,
    ...definedOnly({ minControl, maxControl }),
  };
}

function readMuscle(m: XmlNode, modelGroups: MuscleGroup[]): ThelenMuscle {
  const name = nameOf(m);
  return {
    name,
    ...describeMuscle(name, modelGroups),
    maxIsometricForce: number(m, 'max_isometric_force'),
    optimalFiberLength: number(m, 'optimal_fiber_length'),
    tendonSlackLength: number(m, 'tendon_slack_length'),
    pennationAngleAtOptimal:
      optNumber(m, 'pennation_angle_at_optimal') ?? MUSCLE_DEFAULTS.pennationAngleAtOptimal,
    maxContractionVelocity:
      optNumber(m, 'max_contraction_velocity') ?? MUSCLE_DEFAULTS.maxContractionVelocity,
    fmaxTendonStrain: thelen(m, 'FmaxTendonStrain'),
    fmaxMuscleStrain: thelen(m, 'FmaxMuscleStrain'),
    kShapeActive: thelen(m, 'KshapeActive'),
    kShapePassive: thelen(m, 'KshapePassive'),
    af: thelen(m, 'Af'),
    flen: thelen(m, 'Flen'),
    fvLinearExtrapThreshold: optNumber(m, 'fv_linear_extrap_threshold') ?? fvLinearExtrapThreshold,
    maximumPennationAngle: optNumber(m, 'maximum_pennation_angle') ?? maximumPennationAngle,
    minimumActivation: optNumber(m, 'minimum_activation') ?? minimumActivation,
    activationTimeConstant: thelen(m, 'activation_time_constant'),
    deactivationTimeConstant: thelen(m, 'deactivation_time_constant'),
    path: readPath(m),
    ...wrapsOf(m),
  };
}

/** The properties every muscle class shares; the three that set the muscle's size are required. */
function readCommon(m: XmlNode, modelGroups: MuscleGroup[]) {
  const name = nameOf(m);
  return {
    name,
    ...describeMuscle(name, modelGroups),
    maxIsometricForce: number(m, 'max_isometric_force'),
    optimalFiberLength: number(m, 'optimal_fiber_length'),
    tendonSlackLength: number(m, 'tendon_slack_length'),
    pennationAngleAtOptimal:
      optNumber(m, 'pennation_angle_at_optimal') ?? MUSCLE_DEFAULTS.pennationAngleAtOptimal,
    maxContractionVelocity:
      optNumber(m, 'max_contraction_velocity') ?? MUSCLE_DEFAULTS.maxContractionVelocity,
  };
}

function optBool(node: XmlNode, tag: string): boolean | undefined {
  return optChild(node, tag) ? bool(node, tag) : undefined;
}

/** A curve's property: the file's, else the default (the curve element itself may be absent). */
function curveNumber(curve: XmlNode | undefined, tag: string, fallback: number): number {
  return (curve && optNumber(curve, tag)) ?? fallback;
}

/** An optional curve property; an empty element (OpenSim writes `<x></x>` for an unset one) is absent. */
function curveOptional(curve: XmlNode | undefined, tag: string): number | undefined {
  if (!curve || optChild(curve, tag)?.text === '') return undefined;
  return optNumber(curve, tag);
}

/** Millard2012EquilibriumMuscle: OpenSim 4.6 defaults (Millard2012EquilibriumMuscle.cpp and the curves') for the rest. */
function readMillard(m: XmlNode, modelGroups: MuscleGroup[]): MillardMuscle {
  const d = MILLARD_DEFAULTS;
  const fal = optChild(m, 'ActiveForceLengthCurve');
  const fv = optChild(m, 'ForceVelocityCurve');
  const fpe = optChild(m, 'FiberForceLengthCurve');
  const fse = optChild(m, 'TendonForceLengthCurve');
  const a = ACTIVE_FORCE_LENGTH_DEFAULTS;
  const v = FORCE_VELOCITY_DEFAULTS;
  const fpeOptional = {
    stiffnessAtLowForce: curveOptional(fpe, 'stiffness_at_low_force'),
    stiffnessAtOneNormForce: curveOptional(fpe, 'stiffness_at_one_norm_force'),
    curviness: curveOptional(fpe, 'curviness'),
  };
  const fseOptional = {
    stiffnessAtOneNormForce: curveOptional(fse, 'stiffness_at_one_norm_force'),
    normForceAtToeEnd: curveOptional(fse, 'norm_force_at_toe_end'),
    curviness: curveOptional(fse, 'curviness'),
  };
  return {
    model: 'Millard2012EquilibriumMuscle',
    ...readCommon(m, modelGroups),
    activationTimeConstant: optNumber(m, 'activation_time_constant') ?? d.activationTimeConstant,
    deactivationTimeConstant: optNumber(m, 'deactivation_time_constant') ?? d.deactivationTimeConstant,
    minimumActivation: optNumber(m, 'minimum_activation') ?? d.minimumActivation,
    maximumPennationAngle: optNumber(m, 'maximum_pennation_angle') ?? d.maximumPennationAngle,
    fiberDamping: optNumber(m, 'fiber_damping') ?? d.fiberDamping,
    defaultActivation: optNumber(m, 'default_activation') ?? d.defaultActivation,
    ignoreTendonCompliance: optBool(m, 'ignore_tendon_compliance') ?? MUSCLE_DEFAULTS.ignoreTendonCompliance,
    ignoreActivationDynamics:
      optBool(m, 'ignore_activation_dynamics') ?? MUSCLE_DEFAULTS.ignoreActivationDynamics,
    activeForceLengthCurve: {
      minNormActiveFiberLength: curveNumber(fal, 'min_norm_active_fiber_length', a.minNormActiveFiberLength),
      transitionNormFiberLength: curveNumber(
        fal,
        'transition_norm_fiber_length',
        a.transitionNormFiberLength,
      ),
      maxNormActiveFiberLength: curveNumber(fal, 'max_norm_active_fiber_length', a.maxNormActiveFiberLength),
      shallowAscendingSlope: curveNumber(fal, 'shallow_ascending_slope', a.shallowAscendingSlope),
      minimumValue: curveNumber(fal, 'minimum_value', a.minimumValue),
    },
    forceVelocityCurve: {
      concentricSlopeAtVmax: curveNumber(fv, 'concentric_slope_at_vmax', v.concentricSlopeAtVmax),
      concentricSlopeNearVmax: curveNumber(fv, 'concentric_slope_near_vmax', v.concentricSlopeNearVmax),
      isometricSlope: curveNumber(fv, 'isometric_slope', v.isometricSlope),
      eccentricSlopeAtVmax: curveNumber(fv, 'eccentric_slope_at_vmax', v.eccentricSlopeAtVmax),
      eccentricSlopeNearVmax: curveNumber(fv, 'eccentric_slope_near_vmax', v.eccentricSlopeNearVmax),
      maxEccentricVelocityForceMultiplier: curveNumber(
        fv,
        'max_eccentric_velocity_force_multiplier',
        v.maxEccentricVelocityForceMultiplier,
      ),
      concentricCurviness: curveNumber(fv, 'concentric_curviness', v.concentricCurviness),
      eccentricCurviness: curveNumber(fv, 'eccentric_curviness', v.eccentricCurviness),
    },
    fiberForceLengthCurve: {
      strainAtZeroForce: curveNumber(
        fpe,
        'strain_at_zero_force',
        FIBER_FORCE_LENGTH_DEFAULTS.strainAtZeroForce,
      ),
      strainAtOneNormForce: curveNumber(
        fpe,
        'strain_at_one_norm_force',
        FIBER_FORCE_LENGTH_DEFAULTS.strainAtOneNormForce,
      ),
      ...definedOnly(fpeOptional),
    },
    tendonForceLengthCurve: {
      strainAtOneNormForce: curveNumber(
        fse,
        'strain_at_one_norm_force',
        TENDON_FORCE_LENGTH_DEFAULTS.strainAtOneNormForce,
      ),
      ...definedOnly(fseOptional),
    },
    path: readPath(m),
    ...wrapsOf(m),
  };
}

/** DeGrooteFregly2016Muscle: OpenSim 4.6 defaults (DeGrooteFregly2016Muscle.cpp constructProperties) for the rest. */
function readDeGroote(m: XmlNode, modelGroups: MuscleGroup[]): DeGrooteMuscle {
  const d = DEGROOTE_DEFAULTS;
  const mode = optChild(m, 'tendon_compliance_dynamics_mode')?.text ?? d.tendonComplianceDynamicsMode;
  if (mode !== 'explicit' && mode !== 'implicit') {
    throw new OsimError(`${m.where}/tendon_compliance_dynamics_mode: "${mode}" is not explicit/implicit`);
  }
  const minControl = optControl(m, 'min_control', MUSCLE_DEFAULTS.minControl);
  const maxControl = optControl(m, 'max_control', MUSCLE_DEFAULTS.maxControl);
  return {
    model: 'DeGrooteFregly2016Muscle',
    ...readCommon(m, modelGroups),
    activationTimeConstant: optNumber(m, 'activation_time_constant') ?? d.activationTimeConstant,
    deactivationTimeConstant: optNumber(m, 'deactivation_time_constant') ?? d.deactivationTimeConstant,
    defaultActivation: optNumber(m, 'default_activation') ?? d.defaultActivation,
    defaultNormalizedTendonForce:
      optNumber(m, 'default_normalized_tendon_force') ?? d.defaultNormalizedTendonForce,
    activeForceWidthScale: optNumber(m, 'active_force_width_scale') ?? d.activeForceWidthScale,
    fiberDamping: optNumber(m, 'fiber_damping') ?? d.fiberDamping,
    ignorePassiveFiberForce: optBool(m, 'ignore_passive_fiber_force') ?? d.ignorePassiveFiberForce,
    passiveFiberStrainAtOneNormForce:
      optNumber(m, 'passive_fiber_strain_at_one_norm_force') ?? d.passiveFiberStrainAtOneNormForce,
    tendonStrainAtOneNormForce:
      optNumber(m, 'tendon_strain_at_one_norm_force') ?? d.tendonStrainAtOneNormForce,
    tendonComplianceDynamicsMode: mode,
    activationDynamicsSmoothing:
      optNumber(m, 'activation_dynamics_smoothing') ?? d.activationDynamicsSmoothing,
    ignoreTendonCompliance: optBool(m, 'ignore_tendon_compliance') ?? MUSCLE_DEFAULTS.ignoreTendonCompliance,
    ignoreActivationDynamics:
      optBool(m, 'ignore_activation_dynamics') ?? MUSCLE_DEFAULTS.ignoreActivationDynamics,
    ...definedOnly({ minControl, maxControl }),
    path: readPath(m),
    ...wrapsOf(m),
  };
}

/**
 * Schutte1993Muscle_Deprecated: OpenSim 4.6 defaults (Schutte1993Muscle_Deprecated.cpp constructProperties) for the
 * rest. A passive_force_length_curve the file leaves out stays absent: OpenSim then computes its exponential.
 */
function readSchutte(m: XmlNode, modelGroups: MuscleGroup[]): SchutteMuscle {
  const d = SCHUTTE_DEFAULTS;
  const curve = (tag: string): OsimFunction | undefined => {
    const c = optChild(m, tag);
    return c ? readFunctionIn(c) : undefined;
  };
  const passive = curve('passive_force_length_curve');
  const minControl = optControl(m, 'min_control', MUSCLE_DEFAULTS.minControl);
  const maxControl = optControl(m, 'max_control', MUSCLE_DEFAULTS.maxControl);
  return {
    model: 'Schutte1993Muscle_Deprecated',
    ...readCommon(m, modelGroups),
    timeScale: optNumber(m, 'time_scale') ?? d.timeScale,
    activation1: optNumber(m, 'activation1') ?? d.activation1,
    activation2: optNumber(m, 'activation2') ?? d.activation2,
    damping: optNumber(m, 'damping') ?? d.damping,
    tendonForceLengthCurve: curve('tendon_force_length_curve') ?? SCHUTTE_TENDON_CURVE,
    activeForceLengthCurve: curve('active_force_length_curve') ?? SCHUTTE_ACTIVE_CURVE,
    ...(passive ? { passiveForceLengthCurve: passive } : {}),
    ...definedOnly({ minControl, maxControl }),
    path: readPath(m),
    ...wrapsOf(m),
  };
}

/** RigidTendonMuscle: OpenSim 4.6's default curves (RigidTendonMuscle.cpp constructProperties) where the file has none. */
function readRigidTendon(m: XmlNode, modelGroups: MuscleGroup[]): RigidTendonMuscle {
  const curve = (tag: string, fallback: OsimFunction): OsimFunction => {
    const c = optChild(m, tag);
    return c ? readFunctionIn(c) : fallback;
  };
  const minControl = optControl(m, 'min_control', MUSCLE_DEFAULTS.minControl);
  const maxControl = optControl(m, 'max_control', MUSCLE_DEFAULTS.maxControl);
  return {
    model: 'RigidTendonMuscle',
    ...readCommon(m, modelGroups),
    activeForceLengthCurve: curve('active_force_length_curve', RIGID_TENDON_ACTIVE_CURVE),
    passiveForceLengthCurve: curve('passive_force_length_curve', RIGID_TENDON_PASSIVE_CURVE),
    forceVelocityCurve: curve('force_velocity_curve', RIGID_TENDON_FORCE_VELOCITY_CURVE),
    ...definedOnly({ minControl, maxControl }),
    path: readPath(m),
    ...wrapsOf(m),
  };
}

/** The path's wraps, as a `wraps` entry only when it has some (gait2392's JSON stays as it was). */
function wrapsOf(m: XmlNode): { wraps?: PathWrap[] } {
  const wraps = readPathWraps(child(m, 'GeometryPath'));
  return wraps.length > 0 ? { wraps } : {};
}

function readPath(m: XmlNode): PathPoint[] {
  return path(m, 'GeometryPath', 'PathPointSet', 'objects').children.map(readPathPoint);
}

function readPathPoint(p: XmlNode): PathPoint {
  const name = nameOf(p);
  const body = lastSegment(text(p, 'socket_parent_frame'));
  switch (p.tag) {
    case 'PathPoint':
      return { type: 'fixed', name, body, location: vec3(p, 'location') };
    case 'ConditionalPathPoint': {
      const [lo, hi] = pair(p, 'range');
      return {
        type: 'conditional',
        name,
        body,
        location: vec3(p, 'location'),
        coordinate: coordinateName(text(p, 'socket_coordinate')),
        range: [lo, hi],
      };
    }
    case 'MovingPathPoint':
      // OpenSim 4.6's MovingPathPoint has no <location> property (an old file's is ignored; checked by adding one to
      // gait2392's vas_int_r-P4: same current path); only the x/y/z functions place the point.
      return {
        type: 'moving',
        name,
        body,
        x: movingAxis(p, 'x'),
        y: movingAxis(p, 'y'),
        z: movingAxis(p, 'z'),
      };
    default:
      throw new OsimError(`${p.where}: path point ${p.tag} '${p.attrs.name ?? ''}' is not supported`);
  }
}

function movingAxis(p: XmlNode, axis: 'x' | 'y' | 'z'): { coordinate: string; function: OsimFunction } {
  return {
    coordinate: coordinateName(text(p, `socket_${axis}_coordinate`)),
    function: readFunctionIn(child(p, `${axis}_location`)),
  };
}
