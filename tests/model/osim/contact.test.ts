// The ContactGeometrySet and HuntCrossleyForce reader: the bouncing ball (a Version 20001 document: body_name,
// an unnamed parameter set) and the dynamic walker as OpenSim 4.6 reads them, OpenSim's defaults, and geometry
// the force is not simulated on refused by name.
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
    expect(parseOsim(unused, WALKER).contactGeometry).toHaveLength(7);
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
});
