// The ContactGeometrySet and HuntCrossleyForce, as OpenSim 4.6 reads them (opensim-core
// OpenSim/Simulation/Model/ContactGeometry.cpp, ContactSphere.cpp, ContactHalfSpace.cpp, HuntCrossleyForce.cpp):
// a geometry's frame is its socket_frame (an older document's body_name, ContactGeometry::updateFromXMLNode),
// its location and orientation default to 0; a ContactParameters' stiffness, dissipation and friction default to
// 0 and the force's transition_velocity to 0.01 m/s. ContactSphere and ContactHalfSpace are simulated
// (src/model/force/huntCrossley.ts), and ContactMesh (ContactMesh.cpp: its `filename`, read relative to the model
// file) under an ElasticFoundationForce (ElasticFoundationForce.cpp: the same ContactParametersSet, each mesh's
// stiffness, dissipation and friction as the file gives them; src/model/force/elasticFoundation.ts); a force on
// any other geometry is refused by name.
import type {
  ContactGeometry,
  ElasticFoundationForce,
  HuntCrossleyForce,
  SmoothSphereHalfSpaceForce,
} from '../schema.ts';
import {
  lastSegment,
  nameOf,
  number,
  OsimError,
  optChild,
  optNumber,
  text,
  vec3,
  type XmlNode,
} from './xml.ts';

/**
 * What the model's ContactGeometrySet holds: the geometry simulated, and the kind of every geometry that is no
 * sphere or half-space by name (a ContactMesh is both: only an ElasticFoundationForce takes it).
 */
export interface ContactGeometryRead {
  readonly geometry: ContactGeometry[];
  readonly unsupported: ReadonlyMap<string, string>;
}

/** The ContactSpheres, ContactHalfSpaces and ContactMeshes of the ContactGeometrySet (others by name, unsupported). */
export function readContactGeometry(model: XmlNode): ContactGeometryRead {
  const geometry: ContactGeometry[] = [];
  const unsupported = new Map<string, string>();
  const set = optChild(model, 'ContactGeometrySet');
  const objects = set ? (optChild(set, 'objects')?.children ?? []) : [];
  for (const g of objects) {
    if (g.tag !== 'ContactSphere' && g.tag !== 'ContactHalfSpace') unsupported.set(nameOf(g), g.tag);
    if (g.tag !== 'ContactSphere' && g.tag !== 'ContactHalfSpace' && g.tag !== 'ContactMesh') continue;
    const frame = optChild(g, 'socket_frame')?.text ?? optChild(g, 'body_name')?.text ?? '';
    if (frame === '') throw new OsimError(`${g.where}: missing <socket_frame>`);
    const common = {
      name: nameOf(g),
      body: lastSegment(frame),
      location: optChild(g, 'location') ? vec3(g, 'location') : ([0, 0, 0] as [number, number, number]),
      orientation: optChild(g, 'orientation')
        ? vec3(g, 'orientation')
        : ([0, 0, 0] as [number, number, number]),
    };
    if (g.tag === 'ContactMesh') {
      const file = (optChild(g, 'filename')?.text ?? '').trim();
      // OpenSim reads the file only when a force uses the mesh: one without a file is refused there.
      if (file === '') unsupported.set(common.name, 'ContactMesh without a <filename>');
      else geometry.push({ kind: 'mesh', ...common, file });
    } else
      geometry.push(
        g.tag === 'ContactSphere'
          ? { kind: 'sphere', ...common, radius: number(g, 'radius') }
          : { kind: 'halfSpace', ...common },
      );
  }
  return { geometry, unsupported };
}

/** A HuntCrossleyForce's contact parameters and transition velocity; geometry of another kind is refused. */
export function readHuntCrossleyForce(
  f: XmlNode,
  unsupported: ReadonlyMap<string, string>,
): HuntCrossleyForce {
  return readContactParameters(f, 'HuntCrossleyForce', (g) => unsupported.get(g));
}

/**
 * An ElasticFoundationForce's contact parameters and transition velocity (the 3.x and 4.x files' layout is one:
 * ElasticFoundationForce::ContactParametersSet). Geometry other than ContactMesh, ContactSphere and
 * ContactHalfSpace is refused.
 */
export function readElasticFoundationForce(
  f: XmlNode,
  unsupported: ReadonlyMap<string, string>,
): ElasticFoundationForce {
  return readContactParameters(f, 'ElasticFoundationForce', (g) => {
    const kind = unsupported.get(g);
    return kind === 'ContactMesh' ? undefined : kind;
  });
}

/** A contact force's ContactParametersSet and transition velocity; `refused` gives the kind of a geometry it cannot take. */
function readContactParameters(
  f: XmlNode,
  kind: 'HuntCrossleyForce' | 'ElasticFoundationForce',
  refused: (geometry: string) => string | undefined,
): HuntCrossleyForce {
  const name = nameOf(f);
  const set = optChild(f, `${kind}::ContactParametersSet`);
  const list = set ? (optChild(set, 'objects')?.children ?? []) : [];
  const takes =
    kind === 'HuntCrossleyForce'
      ? 'ContactSphere and ContactHalfSpace'
      : 'ContactMesh, ContactSphere and ContactHalfSpace';
  const parameters = list.map((p) => {
    const text = (optChild(p, 'geometry')?.text ?? '').trim();
    const geometry = text === '' ? [] : text.split(/\s+/);
    for (const g of geometry) {
      const other = refused(g);
      if (other !== undefined) {
        throw new OsimError(
          `${p.where}/geometry: ${other} '${g}' is not supported (${kind} '${name}' is simulated on ${takes})`,
        );
      }
    }
    return {
      geometry,
      stiffness: optNumber(p, 'stiffness') ?? 0,
      dissipation: optNumber(p, 'dissipation') ?? 0,
      staticFriction: optNumber(p, 'static_friction') ?? 0,
      dynamicFriction: optNumber(p, 'dynamic_friction') ?? 0,
      viscousFriction: optNumber(p, 'viscous_friction') ?? 0,
    };
  });
  return { name, transitionVelocity: optNumber(f, 'transition_velocity') ?? 0.01, parameters };
}

/**
 * A SmoothSphereHalfSpaceForce (OpenSim SmoothSphereHalfSpaceForce.cpp): its socket_sphere and socket_half_space
 * (geometry of the ContactGeometrySet, by name; a geometry of another kind is refused) and OpenSim 4.6's defaults
 * (constructProperties): stiffness 1, dissipation and friction 0, transition_velocity 0.01, constant_contact_force
 * 1e-5, hertz_smoothing 300, hunt_crossley_smoothing 50.
 */
export function readSmoothSphereHalfSpaceForce(
  f: XmlNode,
  unsupported: ReadonlyMap<string, string>,
): SmoothSphereHalfSpaceForce {
  const name = nameOf(f);
  const socket = (tag: string) => {
    const g = lastSegment(text(f, tag));
    const kind = unsupported.get(g);
    if (kind !== undefined) {
      throw new OsimError(
        `${f.where}/${tag}: ${kind} '${g}' is not supported (SmoothSphereHalfSpaceForce '${name}' takes a ContactSphere and a ContactHalfSpace)`,
      );
    }
    return g;
  };
  return {
    name,
    sphere: socket('socket_sphere'),
    halfSpace: socket('socket_half_space'),
    stiffness: optNumber(f, 'stiffness') ?? 1,
    dissipation: optNumber(f, 'dissipation') ?? 0,
    staticFriction: optNumber(f, 'static_friction') ?? 0,
    dynamicFriction: optNumber(f, 'dynamic_friction') ?? 0,
    viscousFriction: optNumber(f, 'viscous_friction') ?? 0,
    transitionVelocity: optNumber(f, 'transition_velocity') ?? 0.01,
    constantContactForce: optNumber(f, 'constant_contact_force') ?? 1e-5,
    hertzSmoothing: optNumber(f, 'hertz_smoothing') ?? 300,
    huntCrossleySmoothing: optNumber(f, 'hunt_crossley_smoothing') ?? 50,
  };
}
