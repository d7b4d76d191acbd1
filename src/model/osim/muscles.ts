// Thelen2003Muscle elements and their GeometryPath points.
import { OPENSIM_DEFAULTS } from '../muscle/params.ts';
import type { Muscle, MuscleGroup, OsimFunction, PathPoint } from '../schema.ts';
import { readFunctionIn } from './functions.ts';
import { groupsOf, labelOf, splitName } from './labels.ts';
import {
  child,
  lastSegment,
  nameOf,
  number,
  OsimError,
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

/** Every Thelen2003Muscle in the ForceSet, in file order; `groups` maps muscle name -> model groups. */
export function readMuscles(forceSet: XmlNode, groups: Map<string, MuscleGroup[]>): Muscle[] {
  const objects = child(forceSet, 'objects');
  for (const other of objects.children) {
    if (other.tag !== 'Thelen2003Muscle')
      throw new OsimError(`${other.where}: unsupported force <${other.tag}>`);
  }
  return objects.children.map((m) => readMuscle(m, groups.get(nameOf(m)) ?? []));
}

function readMuscle(m: XmlNode, modelGroups: MuscleGroup[]): Muscle {
  const name = nameOf(m);
  return {
    name,
    label: labelOf(name),
    side: splitName(name).side,
    groups: groupsOf(name, modelGroups),
    maxIsometricForce: number(m, 'max_isometric_force'),
    optimalFiberLength: number(m, 'optimal_fiber_length'),
    tendonSlackLength: number(m, 'tendon_slack_length'),
    pennationAngleAtOptimal: number(m, 'pennation_angle_at_optimal'),
    maxContractionVelocity: number(m, 'max_contraction_velocity'),
    fmaxTendonStrain: number(m, 'FmaxTendonStrain'),
    fmaxMuscleStrain: number(m, 'FmaxMuscleStrain'),
    kShapeActive: number(m, 'KshapeActive'),
    kShapePassive: number(m, 'KshapePassive'),
    af: number(m, 'Af'),
    flen: number(m, 'Flen'),
    fvLinearExtrapThreshold: optNumber(m, 'fv_linear_extrap_threshold') ?? fvLinearExtrapThreshold,
    maximumPennationAngle: optNumber(m, 'maximum_pennation_angle') ?? maximumPennationAngle,
    minimumActivation: optNumber(m, 'minimum_activation') ?? minimumActivation,
    activationTimeConstant: number(m, 'activation_time_constant'),
    deactivationTimeConstant: number(m, 'deactivation_time_constant'),
    path: path(m, 'GeometryPath', 'PathPointSet', 'objects').children.map(readPathPoint),
  };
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
        coordinate: lastSegment(text(p, 'socket_coordinate')),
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
      throw new OsimError(`${p.where}: unsupported path point <${p.tag}>`);
  }
}

function movingAxis(p: XmlNode, axis: 'x' | 'y' | 'z'): { coordinate: string; function: OsimFunction } {
  return {
    coordinate: lastSegment(text(p, `socket_${axis}_coordinate`)),
    function: readFunctionIn(child(p, `${axis}_location`)),
  };
}
