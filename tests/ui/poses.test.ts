import { describe, expect, it } from 'vitest';
import { PoseController } from '../../src/control/poseController.ts';
import { FEET } from '../../src/host/protocol.ts';
import { buildRagdollSpec } from '../../src/model/ragdoll/spec.ts';
import { lungePose, splitStance } from '../../src/model/ragdoll/standing.ts';
import { Simulation } from '../../src/sim/simulation.ts';
import { NAMED_POSES, namedPoseOf, noticeOnFeet, poseNote, SUBTALAR_HINT } from '../../src/ui/poses.ts';
import { loadRepoModel } from '../helpers/model.ts';

describe('named poses', () => {
  const oneLeg = NAMED_POSES.find((p) => p.id === 'one-leg')!;

  it('says what single-leg stance needs on hinge feet and how the foot lifts on subtalar feet', () => {
    const hinge = poseNote(oneLeg, 'hinge', 'free');
    expect(hinge).toMatch(/Feet "ankle \+ subtalar" \(feet=subtalar in the link\)/);
    expect(poseNote(oneLeg, 'subtalar', 'free')).toMatch(/lifts about 1 s after the target is set/);
    // On the bench the feet carry nothing: the plain note on either.
    for (const feet of FEET) expect(poseNote(oneLeg, feet, 'fixed')).toBe(oneLeg.note);
  });

  it('stands on subtalar feet every pose that lifts a foot standing (its stance plans one support), and only those', async () => {
    const model = loadRepoModel();
    for (const p of NAMED_POSES) {
      const sim = await Simulation.create(model, { pelvis: 'free', stride: p.stride ?? 0 });
      try {
        const c = new PoseController(model, sim, { balance: 'qp' });
        c.setTargets(p.targets);
        c.step(1);
        const lifts = c.stance!.support !== 'both';
        expect(p.feet === 'subtalar', p.id).toBe(lifts);
        if (lifts) {
          expect(poseNote(p, 'hinge', 'free'), p.id).toMatch(
            /Feet "ankle \+ subtalar" \(feet=subtalar in the link\), then /,
          );
          expect(poseNote(p, 'subtalar', 'free'), p.id).toMatch(/stands the body on subtalar feet/);
        }
      } finally {
        sim.free();
      }
    }
  });

  it('keeps the other poses as they were, on either feet', () => {
    for (const p of NAMED_POSES.filter((x) => x.standingOn === undefined)) {
      for (const feet of FEET) expect(poseNote(p, feet, 'free')).toBe(p.note);
    }
  });

  it('lunges from its split stance: its targets are lungePose of its stride, rounded to 1e-4 rad', () => {
    const lunge = NAMED_POSES.find((p) => p.id === 'lunge')!;
    const model = loadRepoModel();
    const spec = buildRagdollSpec(model);
    const pose = lungePose(model, spec, splitStance(model, spec, lunge.stride!), lunge.targets.knee_angle_r!);
    for (const [name, value] of Object.entries(lunge.targets)) {
      expect(Math.abs(value - pose[name]!)).toBeLessThanOrEqual(0.5e-4);
    }
    expect(Object.keys(lunge.targets).sort()).toEqual([
      'hip_flexion_l',
      'hip_flexion_r',
      'knee_angle_l',
      'knee_angle_r',
    ]);
    // Only the lunge starts from a stride; its note says what the stride is and why it goes no deeper.
    expect(NAMED_POSES.filter((p) => p.stride !== undefined)).toEqual([lunge]);
    for (const feet of FEET) expect(poseNote(lunge, feet, 'free')).toMatch(/right foot 0\.3 m ahead/);
    expect(poseNote(lunge, 'hinge', 'fixed')).toBe(lunge.note);
  });

  it("adds how to get subtalar feet to the stance's notice that hinge feet cannot roll over one foot", async () => {
    const model = loadRepoModel();
    const sim = await Simulation.create(model, { preset: 'seed', pelvis: 'free' });
    try {
      const controller = new PoseController(model, sim);
      controller.setTargets(oneLeg.targets);
      controller.step(1600);
      const problem = controller.stance!.problem!;
      expect(problem).toMatch(/^cannot bring the centre of mass over the left foot/);
      expect(noticeOnFeet(problem, 'hinge')).toBe(`${problem}. ${SUBTALAR_HINT}`);
      expect(noticeOnFeet(problem, 'subtalar')).toBe(problem);
      expect(noticeOnFeet('', 'hinge')).toBe('');
    } finally {
      sim.free();
    }
  });

  it('finds the named pose of a set of targets, none for others', () => {
    for (const p of NAMED_POSES) expect(namedPoseOf({ ...p.targets })).toBe(p);
    expect(namedPoseOf(null)).toBeNull();
    expect(namedPoseOf({ ...oneLeg.targets, knee_angle_l: -0.1 })).toBeNull();
    expect(namedPoseOf({ hip_flexion_r: 0.7854, knee_angle_r: -1 })).toBeNull();
  });
});
