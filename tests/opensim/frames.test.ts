// Joints on offset frames that stand on other offset frames (tests/fixtures/opensim/frames_chained.osim, written
// with frames.json by scripts/reference/frames.py): every body's frame in ground, as OpenSim 4.6 places it, at the
// default pose and at random ones. The reader composes a chain down to its body (parse.ts socketFrame).
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { forwardKinematics } from '../../src/model/kinematics/forward.ts';
import { parseOsim } from '../../src/model/osim/parse.ts';
import type { AnyModel } from '../../src/model/schema.ts';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));
const fixture = JSON.parse(readFileSync(here('../fixtures/opensim/frames.json'), 'utf8')) as {
  poses: {
    label: string;
    coordinates: Record<string, number>;
    bodies: Record<string, { origin: number[]; rotation: number[] }>;
  }[];
};

interface BodyFramesPose {
  coordinates: Record<string, number>;
  bodies: Record<string, { origin: number[]; rotation: number[] }>;
}

/** Over the poses, the largest distance of a body's origin from OpenSim's (m) and of a rotation entry from its. */
function worstBodyFrames(
  model: AnyModel,
  poses: readonly BodyFramesPose[],
): { origin: number; rotation: number } {
  let origin = 0;
  let rotation = 0;
  for (const pose of poses) {
    const frames = forwardKinematics(model, pose.coordinates);
    for (const [name, ref] of Object.entries(pose.bodies)) {
      const t = frames[name]!.translation;
      origin = Math.max(origin, Math.hypot(t.x - ref.origin[0]!, t.y - ref.origin[1]!, t.z - ref.origin[2]!));
      frames[name]!.rotation.forEach((r, k) => {
        rotation = Math.max(rotation, Math.abs(r - ref.rotation[k]!));
      });
    }
  }
  return { origin, rotation };
}

describe('joints on chained offset frames against OpenSim 4.6', () => {
  it("places every body where OpenSim does: a joint's frame on its own frame, a model frame on a body's", () => {
    const model = parseOsim(
      readFileSync(here('../fixtures/opensim/frames_chained.osim'), 'utf8'),
      'frames.osim',
    );
    const { origin, rotation } = worstBodyFrames(model, fixture.poses);
    expect(fixture.poses.length).toBe(7);
    // Measured: origins 2.8e-16 m, rotation entries 5.6e-16 (the chain composed, its angles written back).
    expect(origin).toBeLessThan(1e-15);
    expect(rotation).toBeLessThan(1e-15);
  });

  it('refuses a loop of frames, naming it', () => {
    const xml = readFileSync(here('../fixtures/opensim/frames_chained.osim'), 'utf8');
    const loop = xml.replace(
      '<socket_parent>/ground</socket_parent>',
      '<socket_parent>../pin_parent</socket_parent>',
    );
    expect(() => parseOsim(loop, 'x.osim')).toThrow('more than 16 frames stand on one another');
  });
});

// StationDefinedFrames (src/model/osim/stationFrame.ts) and coordinate names repeated across joints
// (coordinateNames.ts), against OpenSim 4.6 (tests/fixtures/opensim/station_frames.json, written with
// frames_stations.osim by scripts/reference/station_frames.py): the project's model and opensim-core's
// StationDefinedFrames_Advanced.osim (two FreeJoints of rx, rz, tx, ty, tz each). Every body in ground at the
// default pose and at random ones, coordinates given by their paths.
const stations = JSON.parse(readFileSync(here('../fixtures/opensim/station_frames.json'), 'utf8')) as {
  models: Record<
    string,
    {
      poses: {
        coordinates: Record<string, number>;
        bodies: Record<string, { origin: number[]; rotation: number[] }>;
      }[];
      station_frames: Record<string, { base: string; origin: number[]; rotation: number[] }>;
    }
  >;
};

describe('StationDefinedFrames and repeated coordinate names against OpenSim 4.6', () => {
  for (const [file, ref] of Object.entries(stations.models)) {
    it(`${file}: places every body where OpenSim does`, () => {
      const model = parseOsim(readFileSync(here(`../fixtures/opensim/${file}`), 'utf8'), file);
      const names = new Set(model.coordinates.map((c) => c.name));
      // "/jointset/<joint>/<name>": ours is <name>, or <joint>/<name> where the name repeats.
      const poses = ref.poses.map((pose) => ({
        ...pose,
        coordinates: Object.fromEntries(
          Object.entries(pose.coordinates).map(([p, v]) => {
            const [, , joint, name] = p.split('/');
            return [names.has(name!) ? name! : `${joint}/${name}`, v];
          }),
        ),
      }));
      for (const pose of poses) expect(Object.keys(pose.coordinates).every((n) => names.has(n))).toBe(true);
      const { origin, rotation } = worstBodyFrames(model, poses);
      expect(ref.poses.length).toBe(7);
      // Measured: origins 2.5e-16 / 9.2e-16 m, rotation entries 8.6e-16 / 4.4e-16 (the frames' angles written back).
      expect(origin).toBeLessThan(2e-15);
      expect(rotation).toBeLessThan(2e-15);
    });
  }

  it("names a repeated coordinate by its joint, and a bare reference the first joint's, as OpenSim does", () => {
    const model = parseOsim(readFileSync(here('../fixtures/opensim/frames_stations.osim'), 'utf8'), 'x.osim');
    expect(model.coordinates.map((c) => c.name)).toEqual(['pin/q', 'b1', 'b2', 'b3', 'pin2/q']);
    expect(model.actuators?.map((a) => a.coordinate)).toEqual(['pin/q']);
    const advanced = parseOsim(
      readFileSync(here('../fixtures/opensim/StationDefinedFrames_Advanced.osim'), 'utf8'),
      'x.osim',
    );
    expect(advanced.coordinates.map((c) => c.name)).toEqual([
      'freejoint/rx',
      'ry1',
      'freejoint/rz',
      'freejoint/tx',
      'freejoint/ty',
      'freejoint/tz',
      'freejoint_2/rx',
      'ry2',
      'freejoint_2/rz',
      'freejoint_2/tx',
      'freejoint_2/ty',
      'freejoint_2/tz',
    ]);
  });

  it('refuses stations on different bodies and three points on a line, naming the frame', () => {
    const xml = readFileSync(here('../fixtures/opensim/frames_stations.osim'), 'utf8');
    const apart = xml.replace(
      '<socket_parent_frame>/bodyset/b</socket_parent_frame>',
      '<socket_parent_frame>/bodyset/c</socket_parent_frame>',
    );
    expect(() => parseOsim(apart, 'x.osim')).toThrow(
      /StationDefinedFrame\[b_sdf\]\/socket_point_b: station b2 stands on b, the others on c/,
    );
    const line = xml.replace('<location>-0.05 -0.18 0.04</location>', '<location>0.06 -0.34 0.02</location>');
    expect(() => parseOsim(line, 'x.osim')).toThrow(/b_sdf\]: point_a, point_b and point_c lie on one line/);
    const missing = xml.replace(
      '<socket_point_c>/g3</socket_point_c>',
      '<socket_point_c>/g9</socket_point_c>',
    );
    expect(() => parseOsim(missing, 'x.osim')).toThrow(/g_sdf\]\/socket_point_c: "\/g9" names no Station/);
  });
});
