// Joints on offset frames that stand on other offset frames (tests/fixtures/opensim/frames_chained.osim, written
// with frames.json by scripts/reference/frames.py): every body's frame in ground, as OpenSim 4.6 places it, at the
// default pose and at random ones. The reader composes a chain down to its body (parse.ts socketFrame).
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { forwardKinematics } from '../../src/model/kinematics/forward.ts';
import { parseOsim } from '../../src/model/osim/parse.ts';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));
const fixture = JSON.parse(readFileSync(here('../fixtures/opensim/frames.json'), 'utf8')) as {
  poses: {
    label: string;
    coordinates: Record<string, number>;
    bodies: Record<string, { origin: number[]; rotation: number[] }>;
  }[];
};

describe('joints on chained offset frames against OpenSim 4.6', () => {
  it("places every body where OpenSim does: a joint's frame on its own frame, a model frame on a body's", () => {
    const model = parseOsim(
      readFileSync(here('../fixtures/opensim/frames_chained.osim'), 'utf8'),
      'frames.osim',
    );
    let origin = 0;
    let rotation = 0;
    for (const pose of fixture.poses) {
      const frames = forwardKinematics(model, pose.coordinates);
      for (const [name, ref] of Object.entries(pose.bodies)) {
        const t = frames[name]!.translation;
        origin = Math.max(
          origin,
          Math.hypot(t.x - ref.origin[0]!, t.y - ref.origin[1]!, t.z - ref.origin[2]!),
        );
        frames[name]!.rotation.forEach((r, k) => {
          rotation = Math.max(rotation, Math.abs(r - ref.rotation[k]!));
        });
      }
    }
    expect(fixture.poses.length).toBe(7);
    // Measured: origins 2.8e-16 m, rotation entries 5.6e-16 (the chain composed, its angles written back).
    expect(origin).toBeLessThan(1e-15);
    expect(rotation).toBeLessThan(1e-15);
  });

  it('refuses a StationDefinedFrame and a loop of frames, naming them', () => {
    const xml = readFileSync(here('../fixtures/opensim/frames_chained.osim'), 'utf8');
    const stations = xml.replace('<components>', '<components><StationDefinedFrame name="sdf"/>');
    expect(() => parseOsim(stations, 'x.osim')).toThrow("StationDefinedFrame 'sdf' is not supported");
    const loop = xml.replace(
      '<socket_parent>/ground</socket_parent>',
      '<socket_parent>../pin_parent</socket_parent>',
    );
    expect(() => parseOsim(loop, 'x.osim')).toThrow('more than 16 offset frames stand on one another');
  });
});
