import { describe, expect, it } from 'vitest';
import { readPathWraps, readWrapObjects } from '../../../src/model/osim/wrap.ts';
import { readXml } from '../../../src/model/osim/xml.ts';

// arm26's humerus wrap objects, as the file has them (plus a sphere and a torus).
const BODY = readXml(`<Body name="r_humerus"><WrapObjectSet name="wrapobjectset"><objects>
  <WrapEllipsoid name="TRIlonghh"><active>true</active>
    <xyz_body_rotation>3.00162 -0.85346599999999995 2.5741900000000002</xyz_body_rotation>
    <translation>-0.0077999999999999996 -0.0041000000000000003 -0.0014</translation>
    <quadrant>z</quadrant><dimensions>0.035000000000000003 0.02 0.02</dimensions></WrapEllipsoid>
  <WrapCylinder name="TRI"><active>false</active><quadrant>all</quadrant><radius>0.016</radius><length>0.05</length></WrapCylinder>
  <WrapSphere name="s"><quadrant>-y</quadrant><radius>0.01</radius></WrapSphere>
  <WrapTorus name="t"><inner_radius>0.01</inner_radius><outer_radius>0.05</outer_radius></WrapTorus>
</objects></WrapObjectSet></Body>`);

describe('readWrapObjects', () => {
  it('reads every wrap object of the body with its frame, quadrant (x is +x), active flag and size', () => {
    const [e, c, s, t] = readWrapObjects(BODY, 'r_humerus');
    expect(e).toEqual({
      kind: 'ellipsoid',
      name: 'TRIlonghh',
      body: 'r_humerus',
      translation: [-0.0078, -0.0041, -0.0014],
      xyzBodyRotation: [3.00162, -0.853466, 2.57419],
      quadrant: '+z',
      active: true,
      dimensions: [0.035, 0.02, 0.02],
    });
    expect(c).toMatchObject({
      kind: 'cylinder',
      active: false,
      quadrant: 'all',
      radius: 0.016,
      length: 0.05,
    });
    expect(c).toMatchObject({ translation: [0, 0, 0], xyzBodyRotation: [0, 0, 0] });
    expect(s).toMatchObject({ kind: 'sphere', quadrant: '-y', radius: 0.01, active: true });
    expect(t).toMatchObject({ kind: 'torus', quadrant: 'all', innerRadius: 0.01, outerRadius: 0.05 });
  });

  it('gives none for a body without a WrapObjectSet, and refuses an unknown object or quadrant', () => {
    expect(readWrapObjects(readXml('<Body name="b"/>'), 'b')).toEqual([]);
    const set = (o: string) =>
      readXml(`<Body name="b"><WrapObjectSet><objects>${o}</objects></WrapObjectSet></Body>`);
    expect(() => readWrapObjects(set('<WrapDoubleCylinderObst name="d"/>'), 'b')).toThrow(
      "WrapDoubleCylinderObst 'd' is not supported",
    );
    expect(() =>
      readWrapObjects(
        set('<WrapSphere name="s"><quadrant>xy</quadrant><radius>1</radius></WrapSphere>'),
        'b',
      ),
    ).toThrow("quadrant: quadrant 'xy' is not one of x, -x, y, -y, z, -z, all");
  });
});

describe('readPathWraps', () => {
  it("reads a path's PathWrapSet in order, with OpenSim's defaults (hybrid, all points)", () => {
    const path = readXml(`<GeometryPath name="path"><PathWrapSet><objects>
      <PathWrap name="a"><wrap_object>TRI</wrap_object><method>hybrid</method><range>-1 -1</range></PathWrap>
      <PathWrap name="b"><wrap_object>TRIlonghh</wrap_object><method>midpoint</method><range>1 3</range></PathWrap>
      <PathWrap name="c"><wrap_object>s</wrap_object></PathWrap>
    </objects></PathWrapSet></GeometryPath>`);
    expect(readPathWraps(path)).toEqual([
      { wrapObject: 'TRI', method: 'hybrid', range: [-1, -1] },
      { wrapObject: 'TRIlonghh', method: 'midpoint', range: [1, 3] },
      { wrapObject: 's', method: 'hybrid', range: [-1, -1] },
    ]);
    expect(readPathWraps(readXml('<GeometryPath name="p"/>'))).toEqual([]);
  });
});
