// Coordinate names repeated across joints (src/model/osim/coordinateNames.ts): qualified by their joints,
// references resolved by path or, bare, to the first joint's (as OpenSim 4.6's CoordinateSet finds a name).
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { parseOsim } from '../../../src/model/osim/parse.ts';

const xml = readFileSync(
  fileURLToPath(new URL('../../fixtures/opensim/frames_stations.osim', import.meta.url)),
  'utf8',
);

describe('qualifyCoordinates', () => {
  it('leaves a model without repeated names as it is', () => {
    const single = xml.replace('<Coordinate name="q">\n', '<Coordinate name="q_pin">\n');
    const m = parseOsim(single.replace('<coordinate>q</coordinate>', '<coordinate>q_pin</coordinate>'), 'x');
    expect(m.coordinates.map((c) => c.name)).toEqual(['q_pin', 'b1', 'b2', 'b3', 'q']);
  });

  it('resolves a reference by its path to that joint, and refuses a path to a joint without it', () => {
    const second = parseOsim(
      xml.replace('<coordinate>q</coordinate>', '<coordinate>/jointset/pin2/q</coordinate>'),
      'x',
    );
    expect(second.actuators?.map((a) => a.coordinate)).toEqual(['pin2/q']);
    expect(() =>
      parseOsim(xml.replace('<coordinate>q</coordinate>', '<coordinate>/jointset/ball/q</coordinate>'), 'x'),
    ).toThrow('"/jointset/ball/q" names no coordinate (joint ball has no q)');
  });
});
