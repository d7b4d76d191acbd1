import { describe, expect, it } from 'vitest';
import { FEET } from '../../src/host/protocol.ts';
import { NAMED_POSES, namedPoseOf, poseNote } from '../../src/ui/poses.ts';

describe('named poses', () => {
  const oneLeg = NAMED_POSES.find((p) => p.id === 'one-leg')!;

  it('says what single-leg stance needs on hinge feet and that it starts from t = 0 on subtalar feet', () => {
    const hinge = poseNote(oneLeg, 'hinge', 'free');
    expect(hinge).toMatch(/Feet "ankle \+ subtalar" \(feet=subtalar in the link\)/);
    expect(poseNote(oneLeg, 'subtalar', 'free')).toMatch(/Started from t = 0 with this target/);
    // On the bench the feet carry nothing: the plain note on either.
    for (const feet of FEET) expect(poseNote(oneLeg, feet, 'fixed')).toBe(oneLeg.note);
  });

  it('keeps the other poses as they were, on either feet', () => {
    for (const p of NAMED_POSES.filter((x) => x !== oneLeg)) {
      for (const feet of FEET) expect(poseNote(p, feet, 'free')).toBe(p.note);
    }
  });

  it('finds the named pose of a set of targets, none for others', () => {
    for (const p of NAMED_POSES) expect(namedPoseOf({ ...p.targets })).toBe(p);
    expect(namedPoseOf(null)).toBeNull();
    expect(namedPoseOf({ ...oneLeg.targets, knee_angle_l: -0.1 })).toBeNull();
    expect(namedPoseOf({ hip_flexion_r: 0.7854, knee_angle_r: -1 })).toBeNull();
  });
});
