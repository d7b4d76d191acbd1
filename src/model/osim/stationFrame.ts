// A StationDefinedFrame (OpenSim 4.5+): a frame fixed on a body, placed by four Stations on it, as OpenSim 4.6
// computes it once when it connects the model (opensim-core StationDefinedFrame.cpp calcTransformInBaseFrame):
//   ab = unit(B - A), ac = unit(C - A), ab_x_ac = unit(ab x ac), ab_x_ab_x_ac = unit(ab x ab_x_ac),
// the three vectors the columns of the frame's rotation named by `ab_axis` and `ab_x_ac_axis` (signed axes, "+x" and
// "+y" by default; the third is their cross product's), its origin at origin_point. Every station must stand on
// the same body (through any offset frames), and A, B, C must be three distinct points.
import type { Mat3 } from '../math/mat3.ts';
import type { Transform } from '../math/transform.ts';
import { cross, norm, normalize, sub, type Vec3 } from '../math/vec3.ts';
import { OsimError } from './xml.ts';

/** sin of the angle between B - A and C - A below which the three points are taken to lie on one line. */
const COLLINEAR = 1e-9;

/** A signed frame axis: 0, 1, 2 for x, y, z and +-1. */
interface Direction {
  readonly axis: 0 | 1 | 2;
  readonly sign: 1 | -1;
}

/** "+x", "-y", "z" (case-insensitive axis letter, optional sign), or null where the text is none of these. */
function parseDirection(text: string): Direction | null {
  const m = /^([+-]?)([xyzXYZ])/.exec(text.trim());
  if (m === null) return null;
  const axis = 'xyz'.indexOf(m[2]!.toLowerCase()) as 0 | 1 | 2;
  return { axis, sign: m[1] === '-' ? -1 : 1 };
}

/**
 * The axes ab, ab x ac and ab x (ab x ac) map onto, from the two properties' texts, as OpenSim 4.6 parses them: an
 * unparseable ab_axis falls back to +x, an unparseable ab_x_ac_axis to the axis after ab_axis's, and an
 * ab_x_ac_axis on ab_axis's own axis to the next one too (OpenSim warns and goes on). The third is the cross
 * product of the first two (SimTK CoordinateDirection::crossProductAxis and crossProductSign).
 */
export function stationFrameAxes(
  abAxis: string,
  abXacAxis: string,
): readonly [Direction, Direction, Direction] {
  const ab = parseDirection(abAxis) ?? { axis: 0, sign: 1 };
  const next = ((ab.axis + 1) % 3) as 0 | 1 | 2;
  let second = parseDirection(abXacAxis) ?? { axis: next, sign: 1 };
  if (second.axis === ab.axis) second = { axis: next, sign: 1 };
  const third = (3 - ab.axis - second.axis) as 0 | 1 | 2;
  // e_i x e_j = +e_k for (i, j) cyclic (x y, y z, z x), -e_k otherwise.
  const cyclic = (ab.axis + 1) % 3 === second.axis ? 1 : -1;
  return [ab, second, { axis: third, sign: (ab.sign * second.sign * cyclic) as 1 | -1 }];
}

/**
 * The frame in its base body from the four stations' locations in that body (m) and the two axis properties;
 * `where` names the element in messages.
 */
export function stationDefinedFrame(
  where: string,
  a: Vec3,
  b: Vec3,
  c: Vec3,
  origin: Vec3,
  abAxis: string,
  abXacAxis: string,
): Transform {
  const same = (p: Vec3, q: Vec3) => p.x === q.x && p.y === q.y && p.z === q.z;
  for (const [p, q, what] of [
    [a, b, 'point_b is at point_a'],
    [a, c, 'point_c is at point_a'],
    [b, c, 'point_c is at point_b'],
  ] as const) {
    if (same(p, q))
      throw new OsimError(`${where}: ${what} (a StationDefinedFrame's three points must form a triangle)`);
  }
  const ab = normalize(sub(b, a));
  const ac = normalize(sub(c, a));
  const n = cross(ab, ac);
  // OpenSim normalises whatever is left (a frame of rounding errors); three points this near one line place none.
  if (!(norm(n) > COLLINEAR))
    throw new OsimError(`${where}: point_a, point_b and point_c lie on one line, so they place no frame`);
  const abXac = normalize(n);
  const abXabXac = normalize(cross(ab, abXac));
  const r = [0, 0, 0, 0, 0, 0, 0, 0, 0];
  const axes = stationFrameAxes(abAxis, abXacAxis);
  [ab, abXac, abXabXac].forEach((v, k) => {
    const { axis, sign } = axes[k]!;
    // Column `axis` of the row-major rotation.
    r[axis] = sign * v.x;
    r[3 + axis] = sign * v.y;
    r[6 + axis] = sign * v.z;
  });
  return { rotation: r as unknown as Mat3, translation: origin };
}
