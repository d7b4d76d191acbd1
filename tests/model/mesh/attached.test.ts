// Reading the meshes an .osim hangs on its bodies, and a joint's parent frame.
import { describe, expect, it } from 'vitest';
import { attachedMeshes, jointParentFrame } from '../../../src/model/mesh/attached.ts';

const OSIM = `<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000">
  <Model name="m">
    <BodySet name="bodyset"><objects>
      <Body name="upper">
        <attached_geometry>
          <Mesh name="upper_geom_1"><socket_frame>..</socket_frame><scale_factors>1 2 3</scale_factors><mesh_file>a.vtp</mesh_file></Mesh>
          <Mesh name="upper_geom_2"><socket_frame>/bodyset/upper/marker_frame</socket_frame><mesh_file>b.vtp</mesh_file></Mesh>
        </attached_geometry>
        <components>
          <PhysicalOffsetFrame name="marker_frame">
            <socket_parent>..</socket_parent>
            <translation>0.1 0.2 0.3</translation>
            <orientation>0 0 0</orientation>
          </PhysicalOffsetFrame>
        </components>
      </Body>
      <Body name="lower"><attached_geometry><Mesh name="lower_geom_1"><mesh_file>c.vtp</mesh_file></Mesh></attached_geometry></Body>
      <Body name="bare"></Body>
    </objects></BodySet>
    <JointSet name="jointset"><objects>
      <PinJoint name="first">
        <socket_parent_frame>upper_offset</socket_parent_frame>
        <frames><PhysicalOffsetFrame name="upper_offset"><socket_parent>/bodyset/upper</socket_parent><translation>0 0 0</translation></PhysicalOffsetFrame></frames>
      </PinJoint>
      <PinJoint name="second">
        <socket_parent_frame>upper_offset</socket_parent_frame>
        <frames><PhysicalOffsetFrame name="upper_offset"><socket_parent>/bodyset/upper</socket_parent><translation>0 -0.29 0</translation></PhysicalOffsetFrame></frames>
      </PinJoint>
    </objects></JointSet>
  </Model>
</OpenSimDocument>`;

describe('attachedMeshes', () => {
  it("every body's meshes with their file, scale and frame", () => {
    const meshes = attachedMeshes(OSIM);
    expect(meshes.map((m) => [m.body, m.file, m.name])).toEqual([
      ['upper', 'a.vtp', 'upper_geom_1'],
      ['upper', 'b.vtp', 'upper_geom_2'],
      ['lower', 'c.vtp', 'lower_geom_1'],
    ]);
    expect(meshes[0]!.scale).toEqual([1, 2, 3]);
    expect(meshes[0]!.offset.translation).toEqual({ x: 0, y: 0, z: 0 });
    // On an offset frame of the body: the frame's offset; no scale_factors means 1 1 1.
    expect(meshes[1]!.offset.translation).toEqual({ x: 0.1, y: 0.2, z: 0.3 });
    expect(meshes[1]!.scale).toEqual([1, 1, 1]);
  });

  it('names a frame it cannot find and a mesh without a file', () => {
    expect(() => attachedMeshes(OSIM.replace('/bodyset/upper/marker_frame', 'nowhere'))).toThrow(
      /Mesh\[upper_geom_2\]: socket_frame nowhere is no body or PhysicalOffsetFrame/,
    );
    expect(() => attachedMeshes(OSIM.replace('<mesh_file>c.vtp</mesh_file>', ''))).toThrow(
      /Mesh\[lower_geom_1\]: missing <mesh_file>/,
    );
  });
});

describe('jointParentFrame', () => {
  it("reads the joint's own offset frame when another joint's has the same name (as in arm26)", () => {
    expect(jointParentFrame(OSIM, 'second')).toEqual({
      body: 'upper',
      offset: { rotation: [1, 0, 0, 0, 1, 0, 0, 0, 1], translation: { x: 0, y: -0.29, z: 0 } },
    });
    expect(jointParentFrame(OSIM, 'first').offset.translation).toEqual({ x: 0, y: 0, z: 0 });
    expect(() => jointParentFrame(OSIM, 'third')).toThrow(/the model has no joint third/);
  });
});
