// The wrapping part of a model as OpenSim 4.6 stores it: wrap objects fixed to bodies and each path's wrap
// entries (WrapObject.h, WrapCylinder.h, WrapSphere.h, WrapEllipsoid.h, WrapTorus.h, PathWrap.h). Values are
// exactly the .osim's; the reader (src/model/osim/) parses the spellings with parseQuadrant / parseWrapMethod.
import * as v from 'valibot';

const finite = v.pipe(v.number(), v.finite());
const positive = v.pipe(v.number(), v.finite(), v.gtValue(0));
const nonNegative = v.pipe(v.number(), v.finite(), v.minValue(0));
const name = v.pipe(v.string(), v.minLength(1));
const vec3 = v.tuple([finite, finite, finite]);

/** The side of a wrap object a path may wrap over: one half-space of its frame, or all of it. */
export const WRAP_QUADRANTS = ['all', '+x', '-x', '+y', '-y', '+z', '-z'] as const;
export type WrapQuadrant = (typeof WRAP_QUADRANTS)[number];

/** How an ellipsoid wrap finds its path (PathWrap's method; cylinders, spheres and tori ignore it). */
export const WRAP_METHODS = ['hybrid', 'midpoint', 'axial'] as const;
export type WrapMethod = (typeof WRAP_METHODS)[number];

const common = {
  name,
  /** The body (or `ground`) whose frame holds the wrap object's WrapObjectSet. */
  body: name,
  /** Whether paths wrap over it (WrapObject `active`; an inactive object is skipped). */
  active: v.boolean(),
  /** The wrap object's frame in the body: origin (m) ... */
  translation: vec3,
  /** ... and body-fixed X-Y-Z Euler angles (rad), SimTK's setRotationToBodyFixedXYZ. */
  xyzBodyRotation: vec3,
  quadrant: v.picklist(WRAP_QUADRANTS),
};

export const WrapObjectSchema = v.variant('kind', [
  /** WrapCylinder: axis along the frame's z, centred on its origin (OpenSim refuses a negative radius or length). */
  v.object({ kind: v.literal('cylinder'), ...common, radius: nonNegative, length: nonNegative }),
  v.object({ kind: v.literal('sphere'), ...common, radius: nonNegative }),
  /** WrapEllipsoid: its three semi-axes along the frame's x, y, z (OpenSim checks none; a zero one divides by 0). */
  v.object({ kind: v.literal('ellipsoid'), ...common, dimensions: v.tuple([positive, positive, positive]) }),
  /**
   * WrapTorus: about the frame's z; inner_radius is the tube's, outer_radius the ring's (WrapTorus.h), both
   * above zero and the ring's the larger, as WrapTorus::extendFinalizeFromProperties demands.
   */
  v.pipe(
    v.object({ kind: v.literal('torus'), ...common, innerRadius: positive, outerRadius: positive }),
    v.check((t) => t.outerRadius > t.innerRadius, 'a torus needs outer_radius above inner_radius'),
  ),
]);
export type WrapObject = v.InferOutput<typeof WrapObjectSchema>;
export type WrapKind = WrapObject['kind'];

/** A path's wrap entry (PathWrap): which wrap object, how, and over which of the path's points. */
export const PathWrapSchema = v.object({
  wrapObject: name,
  method: v.picklist(WRAP_METHODS),
  /**
   * [first, last] path point indices as OpenSim stores them: 1-based, -1 for "the path's first" / "its last"
   * (PathWrap `range`, default -1 -1).
   */
  range: v.tuple([v.pipe(v.number(), v.integer()), v.pipe(v.number(), v.integer())]),
});
export type PathWrap = v.InferOutput<typeof PathWrapSchema>;

/**
 * OpenSim's spellings of a quadrant (WrapObject::extendFinalizeFromProperties): x, +x, X, +X, -x, -X (and so
 * for y, z), all, ALL, All; "Unassigned" (the property's default) means all. Anything else throws, as
 * OpenSim's InvalidPropertyValue does.
 */
export function parseQuadrant(text: string): WrapQuadrant {
  if (text === 'all' || text === 'ALL' || text === 'All' || text === 'Unassigned') return 'all';
  const m = /^([+-]?)([xyzXYZ])$/.exec(text);
  if (!m) throw new Error(`quadrant '${text}' is not one of x, -x, y, -y, z, -z, all`);
  return `${m[1] === '-' ? '-' : '+'}${m[2]!.toLowerCase()}` as WrapQuadrant;
}

/**
 * OpenSim's spellings of a wrap method (PathWrap::extendConnectToModel): hybrid, Hybrid, HYBRID and so for
 * midpoint and axial; "Unassigned" means hybrid. Anything else throws.
 */
export function parseWrapMethod(text: string): WrapMethod {
  if (text === 'Unassigned') return 'hybrid';
  for (const method of WRAP_METHODS) {
    const title = method[0]!.toUpperCase() + method.slice(1);
    if (text === method || text === title || text === method.toUpperCase()) return method;
  }
  throw new Error(`wrap method '${text}' is not one of hybrid, midpoint, axial`);
}

/** The quadrant as OpenSim's wrap code uses it: the axis (0, 1, 2; -1 for all) and its sign (+1, -1; 0 for all). */
export function quadrantAxis(quadrant: WrapQuadrant): { axis: -1 | 0 | 1 | 2; sign: -1 | 0 | 1 } {
  if (quadrant === 'all') return { axis: -1, sign: 0 };
  const axis = quadrant[1] === 'x' ? 0 : quadrant[1] === 'y' ? 1 : 2;
  return { axis, sign: quadrant[0] === '-' ? -1 : 1 };
}
