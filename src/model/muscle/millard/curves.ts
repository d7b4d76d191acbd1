// The Millard 2012 muscle curves, built from their OpenSim properties exactly as OpenSim 4.6 builds them
// (OpenSim/Common/SmoothSegmentedFunctionFactory.cpp; the property defaults and the fitted defaults of the optional
// properties from OpenSim/Actuators/ActiveForceLengthCurve.cpp, ForceVelocityCurve.cpp,
// ForceVelocityInverseCurve.cpp, FiberForceLengthCurve.cpp, TendonForceLengthCurve.cpp).
import { cornerControlPoints, SmoothSegmentedCurve } from './bezier.ts';

const ROOT_EPS = Math.sqrt(2.220446049250313e-16);
/** SimTK::SignificantReal = Eps^(7/8). */
export const SIGNIFICANT_REAL = 2.0097183471152322e-14;

/** SmoothSegmentedFunctionFactory::scaleCurviness: curviness 0..1 -> 0.1..0.9 of the way to the corner. */
function scaleCurviness(curviness: number): number {
  return 0.1 + 0.8 * curviness;
}

function check(ok: boolean, curve: string, what: string): void {
  if (!ok) throw new Error(`${curve}: ${what}`);
}

/** ActiveForceLengthCurve properties (OpenSim 4.6 defaults in the comments). */
export interface ActiveForceLengthProps {
  /** min_norm_active_fiber_length (0.47 - 0.0259). */
  readonly minNormActiveFiberLength: number;
  /** transition_norm_fiber_length (0.73). */
  readonly transitionNormFiberLength: number;
  /** max_norm_active_fiber_length (1.8123). */
  readonly maxNormActiveFiberLength: number;
  /** shallow_ascending_slope (0.8616). */
  readonly shallowAscendingSlope: number;
  /** minimum_value (0.1). */
  readonly minimumValue: number;
}

/** OpenSim 4.6 ActiveForceLengthCurve::constructProperties. */
export const ACTIVE_FORCE_LENGTH_DEFAULTS: ActiveForceLengthProps = Object.freeze({
  minNormActiveFiberLength: 0.47 - 0.0259,
  transitionNormFiberLength: 0.73,
  maxNormActiveFiberLength: 1.8123,
  shallowAscendingSlope: 0.8616,
  minimumValue: 0.1,
});

/** createFiberActiveForceLengthCurve(x0, x1, x2 = 1, x3, ylow, dydx, curviness = 1), as ActiveForceLengthCurve calls it. */
export function activeForceLengthCurve(p: ActiveForceLengthProps): SmoothSegmentedCurve {
  const x0 = p.minNormActiveFiberLength;
  const x1 = p.transitionNormFiberLength;
  const x2 = 1;
  const x3 = p.maxNormActiveFiberLength;
  const ylow = p.minimumValue;
  const dydx = p.shallowAscendingSlope;
  const name = 'ActiveForceLengthCurve';
  check(
    x0 >= 0 && x1 > x0 + ROOT_EPS && x2 > x1 + ROOT_EPS && x3 > x2 + ROOT_EPS,
    name,
    '0 <= lce0 < lce1 < 1 < lce3 must hold',
  );
  check(ylow >= 0, name, 'minimum_value must be >= 0');
  check(dydx >= 0 && dydx < (1 - ylow) / (x2 - x1), name, 'shallow_ascending_slope out of range');
  const c = scaleCurviness(1);
  // Shoulder half-width 0.05 x2 (SmoothSegmentedFunctionFactory: "TM.Winter's data has a wider shoulder").
  const xDelta = 0.05 * x2;
  const xs = x2 - xDelta;
  const y0 = 0;
  const dydx0 = 0;
  const y1 = 1 - dydx * (xs - x1);
  const dydx01 = (1.25 * (y1 - y0)) / (x1 - x0);
  const x01 = x0 + 0.5 * (x1 - x0);
  const y01 = y0 + 0.5 * (y1 - y0);
  const x1s = x1 + 0.5 * (xs - x1);
  const y1s = y1 + 0.5 * (1 - y1);
  const dydx1s = dydx;
  const y2 = 1;
  const dydx2 = 0;
  const y3 = 0;
  const dydx3 = 0;
  const x23 = x2 + xDelta + 0.5 * (x3 - (x2 + xDelta));
  const y23 = y2 + 0.5 * (y3 - y2);
  const dydx23 = (y3 - y2) / (x3 - xDelta - (x2 + xDelta));
  return new SmoothSegmentedCurve(
    [
      cornerControlPoints(x0, ylow, dydx0, x01, y01, dydx01, c),
      cornerControlPoints(x01, y01, dydx01, x1s, y1s, dydx1s, c),
      cornerControlPoints(x1s, y1s, dydx1s, x2, y2, dydx2, c),
      cornerControlPoints(x2, y2, dydx2, x23, y23, dydx23, c),
      cornerControlPoints(x23, y23, dydx23, x3, ylow, dydx3, c),
    ],
    x0,
    x3,
    ylow,
    ylow,
    0,
    0,
  );
}

/** ForceVelocityCurve properties (OpenSim 4.6 defaults in the comments). */
export interface ForceVelocityProps {
  /** concentric_slope_at_vmax (0). */
  readonly concentricSlopeAtVmax: number;
  /** concentric_slope_near_vmax (0.25). */
  readonly concentricSlopeNearVmax: number;
  /** isometric_slope (5). */
  readonly isometricSlope: number;
  /** eccentric_slope_at_vmax (0). */
  readonly eccentricSlopeAtVmax: number;
  /** eccentric_slope_near_vmax (0.15). */
  readonly eccentricSlopeNearVmax: number;
  /** max_eccentric_velocity_force_multiplier (1.4). */
  readonly maxEccentricVelocityForceMultiplier: number;
  /** concentric_curviness (0.6). */
  readonly concentricCurviness: number;
  /** eccentric_curviness (0.9). */
  readonly eccentricCurviness: number;
}

/** OpenSim 4.6 ForceVelocityCurve::constructProperties. */
export const FORCE_VELOCITY_DEFAULTS: ForceVelocityProps = Object.freeze({
  concentricSlopeAtVmax: 0,
  concentricSlopeNearVmax: 0.25,
  isometricSlope: 5,
  eccentricSlopeAtVmax: 0,
  eccentricSlopeNearVmax: 0.15,
  maxEccentricVelocityForceMultiplier: 1.4,
  concentricCurviness: 0.6,
  eccentricCurviness: 0.9,
});

/** The four corners of the force-velocity curve (shared by the curve and its inverse). */
function forceVelocityCorners(p: ForceVelocityProps) {
  const fmaxE = p.maxEccentricVelocityForceMultiplier;
  const dydxC = p.concentricSlopeAtVmax;
  const dydxNearC = p.concentricSlopeNearVmax;
  const dydxIso = p.isometricSlope;
  const dydxE = p.eccentricSlopeAtVmax;
  const dydxNearE = p.eccentricSlopeNearVmax;
  const cC = scaleCurviness(p.concentricCurviness);
  const cE = scaleCurviness(p.eccentricCurviness);
  const xC = -1;
  const yC = 0;
  // The "near" points at 0.9 v_max, where the user's near slopes are reached (SmoothSegmentedFunctionFactory).
  const xNearC = -0.9;
  const yNearC = yC + 0.5 * dydxNearC * (xNearC - xC) + 0.5 * dydxC * (xNearC - xC);
  const xIso = 0;
  const yIso = 1;
  const xE = 1;
  const yE = fmaxE;
  const xNearE = 0.9;
  const yNearE = yE + 0.5 * dydxNearE * (xNearE - xE) + 0.5 * dydxE * (xNearE - xE);
  const corners = [
    cornerControlPoints(xC, yC, dydxC, xNearC, yNearC, dydxNearC, cC),
    cornerControlPoints(xNearC, yNearC, dydxNearC, xIso, yIso, dydxIso, cC),
    cornerControlPoints(xIso, yIso, dydxIso, xNearE, yNearE, dydxNearE, cE),
    cornerControlPoints(xNearE, yNearE, dydxNearE, xE, yE, dydxE, cE),
  ];
  return { corners, xC, xE, yC, yE, dydxC, dydxE };
}

function checkCurviness(p: ForceVelocityProps, name: string): void {
  check(
    p.concentricCurviness >= 0 && p.concentricCurviness <= 1,
    name,
    'concentric_curviness must lie in [0, 1]',
  );
  check(
    p.eccentricCurviness >= 0 && p.eccentricCurviness <= 1,
    name,
    'eccentric_curviness must lie in [0, 1]',
  );
}

/** createFiberForceVelocityCurve: f_V of normalised fiber velocity (v / (v_max L_opt)). */
export function forceVelocityCurve(p: ForceVelocityProps): SmoothSegmentedCurve {
  const name = 'ForceVelocityCurve';
  const fmaxE = p.maxEccentricVelocityForceMultiplier;
  check(fmaxE > 1, name, 'max_eccentric_velocity_force_multiplier must exceed 1');
  check(
    p.concentricSlopeAtVmax >= 0 && p.concentricSlopeAtVmax < 1,
    name,
    'concentric_slope_at_vmax must lie in [0, 1)',
  );
  check(
    p.concentricSlopeNearVmax > p.concentricSlopeAtVmax && p.concentricSlopeNearVmax <= 1,
    name,
    'concentric_slope_near_vmax must lie in (concentric_slope_at_vmax, 1]',
  );
  check(p.isometricSlope > 1, name, 'isometric_slope must exceed 1');
  check(
    p.eccentricSlopeAtVmax >= 0 && p.eccentricSlopeAtVmax < fmaxE - 1,
    name,
    'eccentric_slope_at_vmax out of range',
  );
  check(
    p.eccentricSlopeNearVmax >= p.eccentricSlopeAtVmax && p.eccentricSlopeNearVmax < fmaxE - 1,
    name,
    'eccentric_slope_near_vmax out of range',
  );
  checkCurviness(p, name);
  const f = forceVelocityCorners(p);
  return new SmoothSegmentedCurve(f.corners, f.xC, f.xE, f.yC, f.yE, f.dydxC, f.dydxE);
}

/**
 * createFiberForceVelocityInverseCurve: normalised fiber velocity of f_V, the force-velocity curve's control points
 * with x and y swapped, end slopes 1/slope.
 */
export function forceVelocityInverseCurve(p: ForceVelocityProps): SmoothSegmentedCurve {
  const name = 'ForceVelocityInverseCurve';
  const fmaxE = p.maxEccentricVelocityForceMultiplier;
  check(fmaxE > 1, name, 'max_eccentric_velocity_force_multiplier must exceed 1');
  check(
    p.concentricSlopeAtVmax > SIGNIFICANT_REAL && p.concentricSlopeAtVmax < 1,
    name,
    'concentric_slope_at_vmax must lie in (0, 1)',
  );
  check(
    p.concentricSlopeNearVmax > p.concentricSlopeAtVmax && p.concentricSlopeNearVmax < 1,
    name,
    'concentric_slope_near_vmax out of range',
  );
  check(p.isometricSlope > 1, name, 'isometric_slope must exceed 1');
  check(
    p.eccentricSlopeAtVmax > SIGNIFICANT_REAL && p.eccentricSlopeAtVmax < fmaxE - 1,
    name,
    'eccentric_slope_at_vmax out of range',
  );
  check(
    p.eccentricSlopeNearVmax >= p.eccentricSlopeAtVmax && p.eccentricSlopeNearVmax < fmaxE - 1,
    name,
    'eccentric_slope_near_vmax out of range',
  );
  checkCurviness(p, name);
  const f = forceVelocityCorners(p);
  const swapped = f.corners.map((c) => ({ x: c.y, y: c.x }));
  return new SmoothSegmentedCurve(swapped, f.yC, f.yE, f.xC, f.xE, 1 / f.dydxC, 1 / f.dydxE);
}

/** FiberForceLengthCurve properties; the last three are optional in OpenSim and fitted together when all absent. */
export interface FiberForceLengthProps {
  /** strain_at_zero_force (0). */
  readonly strainAtZeroForce: number;
  /** strain_at_one_norm_force (0.7). */
  readonly strainAtOneNormForce: number;
  readonly stiffnessAtLowForce?: number | undefined;
  readonly stiffnessAtOneNormForce?: number | undefined;
  readonly curviness?: number | undefined;
}

export const FIBER_FORCE_LENGTH_DEFAULTS: FiberForceLengthProps = Object.freeze({
  strainAtZeroForce: 0,
  strainAtOneNormForce: 0.7,
});

/** The optional properties in use: as set, or FiberForceLengthCurve::ensureCurveUpToDate's fit. */
export function fiberForceLengthInUse(p: FiberForceLengthProps): {
  kLow: number;
  kIso: number;
  curviness: number;
} {
  const set = [p.stiffnessAtLowForce, p.stiffnessAtOneNormForce, p.curviness].filter(
    (x) => x !== undefined,
  ).length;
  if (set === 3)
    return { kLow: p.stiffnessAtLowForce!, kIso: p.stiffnessAtOneNormForce!, curviness: p.curviness! };
  if (set !== 0) {
    throw new Error(
      'FiberForceLengthCurve: stiffness_at_low_force, stiffness_at_one_norm_force and curviness must be all set or all empty',
    );
  }
  // FiberForceLengthCurve.cpp: the fit to the reference (exponential) passive curve.
  return { kLow: 0.2, kIso: 2 / (p.strainAtOneNormForce - p.strainAtZeroForce), curviness: 0.75 };
}

/** createFiberForceLengthCurve(eZero, eIso, kLow, kIso, curviness): f_PE of normalised fiber length. */
export function fiberForceLengthCurve(p: FiberForceLengthProps): SmoothSegmentedCurve {
  const name = 'FiberForceLengthCurve';
  const eZero = p.strainAtZeroForce;
  const eIso = p.strainAtOneNormForce;
  const { kLow, kIso, curviness } = fiberForceLengthInUse(p);
  check(eIso > eZero, name, 'strain_at_one_norm_force must exceed strain_at_zero_force');
  check(kIso > 1 / (eIso - eZero), name, 'stiffness_at_one_norm_force must exceed 1/(eIso - eZero)');
  check(kLow > 0 && kLow < 1 / (eIso - eZero), name, 'stiffness_at_low_force out of range');
  check(curviness >= 0 && curviness <= 1, name, 'curviness must lie in [0, 1]');
  const c = scaleCurviness(curviness);
  const xZero = 1 + eZero;
  const yZero = 0;
  const xIso = 1 + eIso;
  const yIso = 1;
  const deltaX = Math.min(0.1 * (1 / kIso), 0.1 * (xIso - xZero));
  const xLow = xZero + deltaX;
  const xfoot = xZero + 0.5 * (xLow - xZero);
  const yfoot = 0;
  const yLow = yfoot + kLow * (xLow - xfoot);
  return new SmoothSegmentedCurve(
    [
      cornerControlPoints(xZero, yZero, 0, xLow, yLow, kLow, c),
      cornerControlPoints(xLow, yLow, kLow, xIso, yIso, kIso, c),
    ],
    xZero,
    xIso,
    yZero,
    yIso,
    0,
    kIso,
  );
}

/** TendonForceLengthCurve properties; the last three are optional and fitted together when all absent. */
export interface TendonForceLengthProps {
  /** strain_at_one_norm_force (0.049). */
  readonly strainAtOneNormForce: number;
  readonly stiffnessAtOneNormForce?: number | undefined;
  readonly normForceAtToeEnd?: number | undefined;
  readonly curviness?: number | undefined;
}

export const TENDON_FORCE_LENGTH_DEFAULTS: TendonForceLengthProps = Object.freeze({
  strainAtOneNormForce: 0.049,
});

/** The optional properties in use: as set, or TendonForceLengthCurve::ensureCurveUpToDate's fit. */
export function tendonForceLengthInUse(p: TendonForceLengthProps): {
  kIso: number;
  fToe: number;
  curviness: number;
} {
  const set = [p.stiffnessAtOneNormForce, p.normForceAtToeEnd, p.curviness].filter(
    (x) => x !== undefined,
  ).length;
  if (set === 3)
    return { kIso: p.stiffnessAtOneNormForce!, fToe: p.normForceAtToeEnd!, curviness: p.curviness! };
  if (set !== 0) {
    throw new Error(
      'TendonForceLengthCurve: stiffness_at_one_norm_force, norm_force_at_toe_end and curviness must be all set or all empty',
    );
  }
  // TendonForceLengthCurve.cpp: the fit to the reference (Thelen-like) tendon.
  return { kIso: 1.375 / p.strainAtOneNormForce, fToe: 2 / 3, curviness: 0.5 };
}

/** createTendonForceLengthCurve(eIso, kIso, fToe, curviness): f_SE of normalised tendon length. */
export function tendonForceLengthCurve(p: TendonForceLengthProps): SmoothSegmentedCurve {
  const name = 'TendonForceLengthCurve';
  const eIso = p.strainAtOneNormForce;
  const { kIso, fToe, curviness } = tendonForceLengthInUse(p);
  check(eIso > 0, name, 'strain_at_one_norm_force must exceed 0');
  check(fToe > 0 && fToe < 1, name, 'norm_force_at_toe_end must lie in (0, 1)');
  check(kIso > 1 / eIso, name, 'stiffness_at_one_norm_force must exceed 1/strain_at_one_norm_force');
  check(curviness >= 0 && curviness <= 1, name, 'curviness must lie in [0, 1]');
  const c = scaleCurviness(curviness);
  const x0 = 1;
  const y0 = 0;
  const dydx0 = 0;
  const xIso = 1 + eIso;
  const yIso = 1;
  const dydxIso = kIso;
  const yToe = fToe;
  const xToe = (yToe - 1) / kIso + xIso;
  // The toe's line meets the x axis a tenth of the way to xToe (limits the toe's second derivative).
  const xFoot = 1 + (xToe - 1) / 10;
  const yFoot = 0;
  const yToeMid = yToe * 0.5;
  const xToeMid = (yToeMid - yIso) / kIso + xIso;
  const dydxToeMid = (yToeMid - yFoot) / (xToeMid - xFoot);
  const xToeCtrl = xFoot + 0.5 * (xToeMid - xFoot);
  const yToeCtrl = yFoot + dydxToeMid * (xToeCtrl - xFoot);
  return new SmoothSegmentedCurve(
    [
      cornerControlPoints(x0, y0, dydx0, xToeCtrl, yToeCtrl, dydxToeMid, c),
      cornerControlPoints(xToeCtrl, yToeCtrl, dydxToeMid, xToe, yToe, dydxIso, c),
    ],
    x0,
    xToe,
    y0,
    yToe,
    dydx0,
    dydxIso,
  );
}
