// The ContactGeometrySet and HuntCrossleyForce reader: the bouncing ball (a Version 20001 document: body_name,
// an unnamed parameter set) and the dynamic walker as OpenSim 4.6 reads them, OpenSim's defaults, and geometry
// the force is not simulated on refused by name; SmoothSphereHalfSpaceForce (its test's bouncing ball, Moco's
// 2D_gait, whose forces stand in the model's own components) with OpenSim 4.6's defaults; ElasticFoundationForce
// on ContactMeshes in a 2.x document (the EF bouncing ball), a 3.0 one (the tug of war) and 4.6's layout, its
// two meshes in one force, and its meshes without a file refused by name.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { parseOsim } from '../../../src/model/osim/parse.ts';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));
const text = (file: string) => readFileSync(here(`../../fixtures/opensim/contact/${file}`), 'utf8');
const WALKER = 'dynamic_walker_example_model.osim';

describe('contact reader', () => {
  it('reads the bouncing ball (a Version 20001 document) as OpenSim does', () => {
    const ball = parseOsim(text('BouncingBall_HuntCrossley.osim'), 'BouncingBall_HuntCrossley.osim');
    expect(ball.contactGeometry).toEqual([
      {
        kind: 'halfSpace',
        name: 'floor',
        body: 'ground',
        location: [0, 0, 0],
        orientation: [0, 0, -1.57079633],
      },
      {
        kind: 'sphere',
        name: 'sphere',
        body: 'ball',
        location: [0, 0, 0],
        orientation: [0, 0, 0],
        radius: 0.5,
      },
    ]);
    expect(ball.contactForces).toEqual([
      {
        name: 'contact',
        transitionVelocity: 0.1,
        parameters: [
          {
            geometry: ['sphere', 'floor'],
            stiffness: 10000,
            dissipation: 0.75,
            staticFriction: 0.3,
            dynamicFriction: 0.3,
            viscousFriction: 0.3,
          },
        ],
      },
    ]);
  });

  it("reads the walker's six forces and seven geometries on their socket frames", () => {
    const walker = parseOsim(text(WALKER), WALKER);
    expect(
      walker.contactForces?.map((f) => [f.name, f.transitionVelocity, f.parameters[0]!.geometry]),
    ).toEqual([
      ['LFootForce', 0.1, ['LFootContact', 'PlatformContact']],
      ['RFootForce', 0.1, ['RFootContact', 'PlatformContact']],
      ['LKneeForce', 0.2, ['LKneeContact', 'PlatformContact']],
      ['RKneeForce', 0.2, ['RKneeContact', 'PlatformContact']],
      ['LHipForce', 0.2, ['LHipContact', 'PlatformContact']],
      ['RHipForce', 0.2, ['RHipContact', 'PlatformContact']],
    ]);
    expect(walker.contactGeometry?.map((g) => [g.name, g.body])).toEqual([
      ['PlatformContact', 'Platform'],
      ['LFootContact', 'leftFoot'],
      ['RFootContact', 'RightFoot'],
      ['LKneeContact', 'LeftShank'],
      ['RKneeContact', 'RightShank'],
      ['LHipContact', 'Pelvis'],
      ['RHipContact', 'Pelvis'],
    ]);
    // The walker's bodies give no mass_center: OpenSim's default 0.
    expect(walker.bodies[0]!.massCenter).toEqual([0, 0, 0]);
  });

  it("takes OpenSim's defaults for what a ContactParameters and its force leave out", () => {
    const xml = text(WALKER)
      .replace('<transition_velocity>0.10000000000000001</transition_velocity>', '')
      .replace('<dissipation>2</dissipation>', '');
    const f = parseOsim(xml, WALKER).contactForces![0]!;
    expect(f.transitionVelocity).toBe(0.01);
    expect(f.parameters[0]!.dissipation).toBe(0);
  });

  it('refuses a HuntCrossleyForce on a ContactMesh by name, and reads one no force uses past', () => {
    const mesh =
      '<ContactMesh name="PlatformContact"><socket_frame>/bodyset/Platform</socket_frame><filename>p.obj</filename></ContactMesh>';
    const swapped = text(WALKER).replace(
      /<ContactHalfSpace name="PlatformContact">[\s\S]*?<\/ContactHalfSpace>/,
      mesh,
    );
    expect(() => parseOsim(swapped, WALKER)).toThrow(
      /ContactMesh 'PlatformContact' is not supported \(HuntCrossleyForce 'LFootForce' is simulated on ContactSphere and ContactHalfSpace\)/,
    );
    const unused = text(WALKER).replace(
      '<ContactSphere name="LFootContact">',
      `${mesh.replace('PlatformContact', 'spare')}<ContactSphere name="LFootContact">`,
    );
    // Read as the eighth geometry (an ElasticFoundationForce could use it).
    expect(parseOsim(unused, WALKER).contactGeometry).toHaveLength(8);
  });

  it('names a force whose geometry is not in the set', () => {
    const xml = text(WALKER).replace(
      '<geometry>LFootContact PlatformContact</geometry>',
      '<geometry>LFootContact Nowhere</geometry>',
    );
    expect(() => parseOsim(xml, WALKER)).toThrow(
      /contactForces\[0\] \(LFootForce\)\.parameters\[0\]\.geometry\[1\]: unknown contact geometry "Nowhere"/,
    );
  });

  it("reads SmoothSphereHalfSpaceForces, in the ForceSet or the model's own components, with OpenSim's defaults", () => {
    const ball = parseOsim(text('BouncingBall_SmoothSphereHalfSpace.osim'), 'ball.osim');
    expect(ball.smoothContacts).toEqual([
      {
        name: 'contact',
        sphere: 'sphere',
        halfSpace: 'floor',
        stiffness: 10000,
        dissipation: 0.75,
        staticFriction: 0.3,
        dynamicFriction: 0.3,
        viscousFriction: 0.3,
        transitionVelocity: 0.1,
        // SmoothSphereHalfSpaceForce::constructProperties.
        constantContactForce: 1e-5,
        hertzSmoothing: 300,
        huntCrossleySmoothing: 50,
      },
    ]);
    expect(ball.contactForces).toBeUndefined();
    const gait = parseOsim(text('2D_gait.osim'), '2D_gait.osim');
    expect(gait.smoothContacts!.map((f) => [f.name, f.sphere, f.halfSpace])).toEqual([
      ['contactHeel_r', 'heel_r', 'floor'],
      ['contactHeel_l', 'heel_l', 'floor'],
      ['contactFront_r', 'front_r', 'floor'],
      ['contactFront_l', 'front_l', 'floor'],
    ]);
    // Its components' CoordinateActuator too, after the ForceSet's 18 muscles.
    expect(gait.muscles).toHaveLength(18);
    expect(gait.actuators!.map((a) => a.coordinate)).toEqual(['lumbar']);
  });

  it('refuses a SmoothSphereHalfSpaceForce on geometry of another kind, and one whose sphere is a half-space', () => {
    const xml = text('BouncingBall_SmoothSphereHalfSpace.osim');
    const mesh = xml
      .replace('<ContactSphere name="sphere">', '<ContactMesh name="sphere">')
      .replace('</ContactSphere>', '<filename>ball.obj</filename></ContactMesh>');
    expect(() => parseOsim(mesh, 'x.osim')).toThrow(
      /socket_sphere: ContactMesh 'sphere' is not supported \(SmoothSphereHalfSpaceForce 'contact' takes a ContactSphere and a ContactHalfSpace\)/,
    );
    const swapped = xml.replace(
      '<socket_sphere>/contactgeometryset/sphere</socket_sphere>',
      '<socket_sphere>/contactgeometryset/floor</socket_sphere>',
    );
    expect(() => parseOsim(swapped, 'x.osim')).toThrow(
      /smoothContacts\[0\] \(contact\)\.sphere: "floor" is no contact sphere/,
    );
  });

  it('reads ElasticFoundationForces on ContactMeshes in 2.x, 3.0 and 4.6 documents as OpenSim does', () => {
    const ball = parseOsim(text('BouncingBallModelEF.osim'), 'BouncingBallModelEF.osim');
    expect(ball.contactGeometry!.find((g) => g.name === 'sphere')).toEqual({
      kind: 'mesh',
      name: 'sphere',
      body: 'ball',
      location: [0, 0, 0],
      orientation: [0, 0, 0],
      file: 'sphere.obj',
    });
    expect(ball.elasticForces).toEqual([
      {
        name: 'contact',
        transitionVelocity: 0.1,
        parameters: [
          {
            geometry: ['sphere', 'floor'],
            stiffness: 10000,
            dissipation: 0.75,
            staticFriction: 0.3,
            dynamicFriction: 0.3,
            viscousFriction: 0.3,
          },
        ],
      },
    ]);
    expect(ball.contactForces).toBeUndefined();
    for (const file of ['tugOfWar_model_ThelenOnly.osim', 'tug_of_war_block_EF.osim']) {
      const tug = parseOsim(text(file), file);
      expect(tug.elasticForces).toEqual([
        {
          name: 'elasticfoundationforce',
          transitionVelocity: 0.01,
          parameters: [
            {
              geometry: ['cube', 'floor'],
              stiffness: 1e8,
              dissipation: 0.01,
              staticFriction: 0,
              dynamicFriction: 0.25,
              viscousFriction: 0,
            },
          ],
        },
      ]);
      expect(tug.contactGeometry!.map((g) => [g.name, g.kind, g.body])).toEqual([
        ['floor', 'halfSpace', 'ground'],
        ['cube', 'mesh', 'block'],
      ]);
    }
  });

  it('reads an ElasticFoundationForce on two meshes, and refuses one on a mesh without a file by name', () => {
    const xml = text('block_on_sphere_EF.osim');
    const twice = xml
      .replace(
        '<ContactSphere name="dome">',
        '<ContactMesh name="lid"><socket_frame>/ground</socket_frame><filename>blockRemesh192.obj</filename></ContactMesh><ContactSphere name="dome">',
      )
      .replace('<geometry>cube dome</geometry>', '<geometry>cube dome lid</geometry>');
    const model = parseOsim(twice, 'x.osim');
    expect(model.elasticForces![0]!.parameters[0]!.geometry).toEqual(['cube', 'dome', 'lid']);
    expect(model.contactGeometry!.map((g) => g.kind)).toEqual(['mesh', 'sphere', 'mesh']);
    const unnamed = xml.replace('<filename>blockRemesh192.obj</filename>', '');
    expect(() => parseOsim(unnamed, 'x.osim')).toThrow(
      /geometry: ContactMesh without a <filename> 'cube' is not supported \(ElasticFoundationForce 'contact' is simulated on ContactMesh, ContactSphere and ContactHalfSpace\)/,
    );
    // A mesh without a file that no force uses is read past.
    expect(
      parseOsim(unnamed.replace('<geometry>cube dome</geometry>', '<geometry>dome</geometry>'), 'x.osim')
        .contactGeometry,
    ).toHaveLength(1);
  });
});
