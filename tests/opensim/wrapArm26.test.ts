// arm26 end to end: the project's conversion of arm26.osim (tests/fixtures/opensim/models/arm26.json, read by the
// .osim reader) through the readable geometry (forward kinematics, path points, WrappedPath) at wrap.json's 40
// seeded poses, against OpenSim 4.6's length and computeMomentArm there (scripts/reference/wrap.py).
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { parseAnyModel } from '../../src/model/load.ts';
import { momentArms, mtuLength } from '../../src/model/path/geometry.ts';
import { loadWrapFixture } from './wrapFixture.ts';

const arm26 = loadWrapFixture().arm26;
const model = parseAnyModel(
  JSON.parse(
    readFileSync(fileURLToPath(new URL('../fixtures/opensim/models/arm26.json', import.meta.url)), 'utf8'),
  ),
);

describe('arm26 through the reader, kinematics and wrapping', () => {
  for (const muscle of Object.keys(arm26.paths))
    it(muscle, () => {
      let length = 0;
      let momentArm = 0;
      // measured worst: length 1.3e-15 m (TRIlong), moment arm 2.1e-15 m (TRIlong)
      for (const s of arm26.samples) {
        const ref = s.paths[muscle]!;
        length = Math.max(length, Math.abs(mtuLength(model, muscle, s.pose) - ref.length));
        const ma = momentArms(model, muscle, s.pose);
        for (const q of arm26.coordinates)
          momentArm = Math.max(momentArm, Math.abs((ma[q] ?? 0) - ref.momentArm[q]!));
      }
      expect(length).toBeLessThan(1e-13);
      expect(momentArm).toBeLessThan(1e-13);
    });
});
