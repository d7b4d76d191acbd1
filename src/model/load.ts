// Validates an app model (public/muscles.json): the valibot schema, then the cross-references the schema
// cannot see. Errors name the field path and the muscle/body/joint by name.
import * as v from 'valibot';
import {
  type AnyModel,
  AnyModelSchema,
  isConstantFunction,
  isCustomJoint,
  type Model,
  ModelSchema,
  type OsimFunction,
} from './schema.ts';

/** An invalid model; the message lists up to MAX_LISTED issues as "path (name).field: problem". */
export class ModelError extends Error {
  override name = 'ModelError';
  constructor(readonly issues: readonly string[]) {
    const shown = issues.slice(0, MAX_LISTED).join('\n  ');
    const more = issues.length > MAX_LISTED ? `\n  ... and ${issues.length - MAX_LISTED} more` : '';
    super(`invalid model: ${shown}${more}`);
  }
}

const MAX_LISTED = 5;

export function parseModel(json: unknown): Model {
  const result = v.safeParse(ModelSchema, json);
  if (!result.success) throw new ModelError(result.issues.map(describeIssue));
  const issues = crossReferenceIssues(result.output);
  if (issues.length > 0) throw new ModelError(issues);
  return result.output;
}

/** A model whose muscles may be of any class the reader knows (Thelen, Millard, De Groote): same checks. */
export function parseAnyModel(json: unknown): AnyModel {
  const result = v.safeParse(AnyModelSchema, json);
  if (!result.success) throw new ModelError(result.issues.map(describeIssue));
  const issues = crossReferenceIssues(result.output);
  if (issues.length > 0) throw new ModelError(issues);
  return result.output;
}

/** "muscles[10] (sar_r).optimalFiberLength: Invalid value: ..." from a valibot issue. */
function describeIssue(issue: v.BaseIssue<unknown>): string {
  let where = '';
  for (const item of issue.path ?? []) {
    const key = item.key;
    where += typeof key === 'number' ? `[${key}]` : `${where === '' ? '' : '.'}${String(key)}`;
    const value = item.value as { name?: unknown } | null | undefined;
    if (typeof value === 'object' && value !== null && typeof value.name === 'string')
      where += ` (${value.name})`;
  }
  return `${where || '(root)'}: ${issue.message}`;
}

function crossReferenceIssues(model: AnyModel): string[] {
  const issues: string[] = [];
  const at = (path: string, problem: string) => issues.push(`${path}: ${problem}`);
  const bodies = new Set(model.bodies.map((b) => b.name));
  const coordinates = new Set(model.coordinates.map((c) => c.name));
  const joints = new Set(model.joints.map((j) => j.name));
  const frames = new Set([...bodies, 'ground']);

  uniqueNames('bodies', model.bodies, at);
  uniqueNames('joints', model.joints, at);
  uniqueNames('coordinates', model.coordinates, at);
  uniqueNames('muscles', model.muscles, at);
  if (bodies.has('ground')) at('bodies', 'ground is not a body of the model');

  const parentOf = new Map<string, string>();
  model.joints.forEach((j, ji) => {
    const jp = `joints[${ji}] (${j.name})`;
    if (!frames.has(j.parent)) at(`${jp}.parent`, `unknown body "${j.parent}"`);
    if (!bodies.has(j.child)) at(`${jp}.child`, `unknown body "${j.child}"`);
    else if (parentOf.has(j.child))
      at(`${jp}.child`, `body "${j.child}" is already the child of another joint`);
    else parentOf.set(j.child, j.parent);
    if (!isCustomJoint(j)) {
      j.coordinates.forEach((c, ci) => {
        if (!coordinates.has(c)) at(`${jp}.coordinates[${ci}]`, `unknown coordinate "${c}"`);
      });
      return;
    }
    j.spatialTransform.forEach((a, ai) => {
      const ap = `${jp}.spatialTransform[${ai}] (${a.name})`;
      a.coordinates.forEach((c, ci) => {
        if (!coordinates.has(c)) at(`${ap}.coordinates[${ci}]`, `unknown coordinate "${c}"`);
      });
      if (!isConstantFunction(a.function) && a.coordinates.length !== 1) {
        at(
          `${ap}.coordinates`,
          `a ${a.function.type} axis needs exactly one coordinate, has ${a.coordinates.length}`,
        );
      }
      splineLengths(`${ap}.function`, a.function, at);
    });
  });
  for (const [bi, b] of model.bodies.entries()) {
    if (!parentOf.has(b.name)) at(`bodies[${bi}] (${b.name})`, 'no joint has this body as its child');
    else if (!reachesGround(b.name, parentOf))
      at(`bodies[${bi}] (${b.name})`, 'its joint chain does not reach ground');
  }

  model.coordinates.forEach((c, ci) => {
    if (!joints.has(c.joint)) at(`coordinates[${ci}] (${c.name}).joint`, `unknown joint "${c.joint}"`);
  });

  const wrapObjects = new Set((model.wrapObjects ?? []).map((w) => w.name));
  uniqueNames('wrapObjects', model.wrapObjects ?? [], at);
  (model.wrapObjects ?? []).forEach((w, wi) => {
    if (!frames.has(w.body)) at(`wrapObjects[${wi}] (${w.name}).body`, `unknown body "${w.body}"`);
  });
  const dependents = new Set<string>();
  (model.constraints ?? []).forEach((c, ci) => {
    const cp = `constraints[${ci}] (${c.name})`;
    for (const k of ['independent', 'dependent'] as const) {
      if (!coordinates.has(c[k])) at(`${cp}.${k}`, `unknown coordinate "${c[k]}"`);
    }
    if (c.independent === c.dependent) at(`${cp}.dependent`, 'a coordinate coupled to itself');
    if (dependents.has(c.dependent)) at(`${cp}.dependent`, `"${c.dependent}" is already coupled`);
    dependents.add(c.dependent);
    splineLengths(`${cp}.function`, c.function, at);
  });
  uniqueNames('bodyConstraints', model.bodyConstraints ?? [], at);
  (model.bodyConstraints ?? []).forEach((c, ci) => {
    for (const k of ['body1', 'body2'] as const) {
      if (!frames.has(c[k])) at(`bodyConstraints[${ci}] (${c.name}).${k}`, `unknown body "${c[k]}"`);
    }
    if (c.body1 === c.body2) at(`bodyConstraints[${ci}] (${c.name}).body2`, 'a body constrained to itself');
  });
  uniqueNames('actuators', model.actuators ?? [], at);
  (model.actuators ?? []).forEach((a, ai) => {
    if (!coordinates.has(a.coordinate))
      at(`actuators[${ai}] (${a.name}).coordinate`, `unknown coordinate "${a.coordinate}"`);
  });
  uniqueNames('limitForces', model.limitForces ?? [], at);
  (model.limitForces ?? []).forEach((f, fi) => {
    if (!coordinates.has(f.coordinate))
      at(`limitForces[${fi}] (${f.name}).coordinate`, `unknown coordinate "${f.coordinate}"`);
    if (!(f.lowerLimit <= f.upperLimit))
      at(`limitForces[${fi}] (${f.name}).lowerLimit`, `${f.lowerLimit} is above upperLimit ${f.upperLimit}`);
  });

  uniqueNames('contactGeometry', model.contactGeometry ?? [], at);
  const geometry = new Set((model.contactGeometry ?? []).map((g) => g.name));
  (model.contactGeometry ?? []).forEach((g, gi) => {
    if (!frames.has(g.body)) at(`contactGeometry[${gi}] (${g.name}).body`, `unknown body "${g.body}"`);
  });
  uniqueNames('smoothContacts', model.smoothContacts ?? [], at);
  const kindOf = new Map((model.contactGeometry ?? []).map((g) => [g.name, g.kind]));
  (model.smoothContacts ?? []).forEach((f, fi) => {
    for (const [k, kind] of [
      ['sphere', 'sphere'],
      ['halfSpace', 'halfSpace'],
    ] as const) {
      if (kindOf.get(f[k]) !== kind)
        at(`smoothContacts[${fi}] (${f.name}).${k}`, `"${f[k]}" is no contact ${kind} of the model`);
    }
  });
  for (const key of ['contactForces', 'elasticForces'] as const) {
    uniqueNames(key, model[key] ?? [], at);
    (model[key] ?? []).forEach((f, fi) => {
      f.parameters.forEach((p, pi) => {
        p.geometry.forEach((g, gi) => {
          const where = `${key}[${fi}] (${f.name}).parameters[${pi}].geometry[${gi}]`;
          if (!geometry.has(g)) at(where, `unknown contact geometry "${g}"`);
          // A HuntCrossleyForce acts on spheres and half-spaces only (an ElasticFoundationForce on meshes too).
          else if (key === 'contactForces' && kindOf.get(g) === 'mesh')
            at(where, `"${g}" is a contact mesh, which a HuntCrossleyForce does not take`);
        });
      });
    });
  }

  uniqueNames('springs', model.springs ?? [], at);
  (model.springs ?? []).forEach((f, fi) => {
    for (const k of ['body1', 'body2'] as const)
      if (!frames.has(f[k])) at(`springs[${fi}] (${f.name}).${k}`, `unknown body "${f[k]}"`);
  });
  uniqueNames('bushings', model.bushings ?? [], at);
  (model.bushings ?? []).forEach((f, fi) => {
    for (const k of ['body1', 'body2'] as const)
      if (!frames.has(f[k])) at(`bushings[${fi}] (${f.name}).${k}`, `unknown body "${f[k]}"`);
  });
  uniqueNames('pathForces', model.pathForces ?? [], at);
  (model.pathForces ?? []).forEach((f, fi) => {
    if (f.kind === 'Ligament')
      splineLengths(`pathForces[${fi}] (${f.name}).forceLengthCurve`, f.forceLengthCurve, at);
  });
  uniqueNames('prescribedForces', model.prescribedForces ?? [], at);
  (model.prescribedForces ?? []).forEach((f, fi) => {
    const fp = `prescribedForces[${fi}] (${f.name})`;
    if (!frames.has(f.body)) at(`${fp}.body`, `unknown body "${f.body}"`);
    for (const k of ['force', 'point', 'torque'] as const) {
      f[k]?.forEach((fn, i) => {
        splineLengths(`${fp}.${k}[${i}]`, fn, at);
      });
    }
  });
  // Controls are set by name: a body actuator's may not be a CoordinateActuator's.
  uniqueNames(
    'actuators and bodyActuators',
    [...(model.actuators ?? []), ...(model.bodyActuators ?? [])],
    at,
  );
  (model.bodyActuators ?? []).forEach((a, ai) => {
    const bodies = a.kind === 'point' ? { body: a.body } : { bodyA: a.bodyA, bodyB: a.bodyB };
    for (const [k, b] of Object.entries(bodies))
      if (!frames.has(b)) at(`bodyActuators[${ai}] (${a.name}).${k}`, `unknown body "${b}"`);
  });
  const paths = [
    ...model.muscles.map((m, mi) => ({ m, where: `muscles[${mi}]` })),
    ...(model.pathForces ?? []).map((m, mi) => ({ m, where: `pathForces[${mi}]` })),
  ];
  paths.forEach(({ m, where }) => {
    (m.wraps ?? []).forEach((w, wi) => {
      if (!wrapObjects.has(w.wrapObject))
        at(`${where} (${m.name}).wraps[${wi}].wrapObject`, `unknown wrap object "${w.wrapObject}"`);
    });
    m.path.forEach((p, pi) => {
      const pp = `${where} (${m.name}).path[${pi}] (${p.name})`;
      if (!frames.has(p.body)) at(`${pp}.body`, `unknown body "${p.body}"`);
      if (p.type === 'conditional' && !coordinates.has(p.coordinate)) {
        at(`${pp}.coordinate`, `unknown coordinate "${p.coordinate}"`);
      }
      if (p.type === 'moving') {
        for (const k of ['x', 'y', 'z'] as const) {
          if (!coordinates.has(p[k].coordinate))
            at(`${pp}.${k}.coordinate`, `unknown coordinate "${p[k].coordinate}"`);
          splineLengths(`${pp}.${k}.function`, p[k].function, at);
        }
      }
    });
  });
  return issues;
}

function uniqueNames(
  list: string,
  items: readonly { name: string }[],
  at: (p: string, m: string) => void,
): void {
  const seen = new Set<string>();
  items.forEach((it, i) => {
    if (seen.has(it.name)) at(`${list}[${i}] (${it.name}).name`, `duplicate name "${it.name}"`);
    seen.add(it.name);
  });
}

function splineLengths(path: string, f: OsimFunction, at: (p: string, m: string) => void): void {
  if ((f.type === 'simmSpline' || f.type === 'piecewiseLinear') && f.x.length !== f.y.length) {
    at(`${path}.y`, `spline has ${f.x.length} x values but ${f.y.length} y values`);
  }
  if (f.type === 'multiplier') splineLengths(`${path}.function`, f.function, at);
}

/** Walks parent links from `body`; false on a cycle (the walk is bounded by the number of links). */
function reachesGround(body: string, parentOf: ReadonlyMap<string, string>): boolean {
  let at: string | undefined = body;
  for (let steps = 0; steps <= parentOf.size; steps++) {
    if (at === 'ground') return true;
    at = at === undefined ? undefined : parentOf.get(at);
    if (at === undefined) return false;
  }
  return false;
}
