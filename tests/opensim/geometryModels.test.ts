// Joint kinematics, couplers, MTU lengths and moment arms of OpenSim's distributed models and a synthetic model of
// every joint type, against OpenSim 4.6 (tests/fixtures/opensim/geometry_models.json, written by
// scripts/reference/geometry_models.py). The distributed models are read from the project's conversions in
// tests/fixtures/opensim/models/ (npm run model:import) and public/muscles-millard.json; the synthetic one from
// its .osim itself, which exercises the reader on every element it holds.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { forwardKinematics } from '../../src/model/kinematics/forward.ts';
import { coordinateVector, kinematicTree } from '../../src/model/kinematics/tree.ts';
import { parseAnyModel } from '../../src/model/load.ts';
import { parseOsim } from '../../src/model/osim/parse.ts';
import { poseReport } from '../../src/model/path/report.ts';
import type { AnyModel } from '../../src/model/schema.ts';

interface FixtureMuscle {
  length: number;
  moment_arms: Record<string, number>;
}
interface FixturePose {
  label: string;
  coordinates: Record<string, number>;
  bodies: Record<string, { origin: [number, number, number]; rotation: number[] }>;
  muscles: Record<string, FixtureMuscle>;
  no_wrap?: Record<string, FixtureMuscle>;
}
interface FixtureModel {
  model: string;
  independent: string[];
  couplers: { dependent: string; independent: string; scale_factor: number }[];
  wrapped: string[];
  poses: FixturePose[];
}

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));
const fixture = JSON.parse(readFileSync(here('../fixtures/opensim/geometry_models.json'), 'utf8')) as {
  models: FixtureModel[];
};

const SYNTHETIC = 'geometry_synthetic.osim';

function load(file: string): AnyModel {
  if (file === SYNTHETIC) return parseOsim(readFileSync(here(`../fixtures/opensim/${file}`), 'utf8'), file);
  const json = file.startsWith('gait2392_millard')
    ? here('../../public/muscles-millard.json')
    : here(`../fixtures/opensim/models/${file.replace(/\.osim$/, '.json')}`);
  return parseAnyModel(JSON.parse(readFileSync(json, 'utf8')));
}

interface Worst {
  error: number;
  where: string;
}
const none = (): Worst => ({ error: 0, where: '' });
function track(w: Worst, error: number, where: string): void {
  if (!(error <= w.error)) {
    w.error = Number.isNaN(error) ? Number.POSITIVE_INFINITY : error;
    w.where = where;
  }
}

/** The model with every wrap object inactive, as the fixture's `no_wrap` entries were measured. */
function withoutWraps(model: AnyModel): AnyModel {
  return { ...model, wrapObjects: (model.wrapObjects ?? []).map((w) => ({ ...w, active: false })) };
}

/** The worst errors of one model over its poses, in the fixture's order (a wrap keeps what its last pose found). */
function compare(fm: FixtureModel) {
  const model = load(fm.model);
  const bare = withoutWraps(model);
  const tree = kinematicTree(model);
  const worst = {
    coordinate: none(),
    origin: none(),
    rotation: none(),
    length: none(),
    momentArm: none(),
    bareLength: none(),
    bareMomentArm: none(),
  };
  let arms = 0;
  for (const pose of fm.poses) {
    const given = Object.fromEntries(fm.independent.map((c) => [c, pose.coordinates[c]!]));
    const q = coordinateVector(tree, given);
    tree.coordinates.forEach((c, i) => {
      track(worst.coordinate, Math.abs(q[i]! - pose.coordinates[c]!), `${c} at ${pose.label}`);
    });
    const frames = forwardKinematics(model, given);
    for (const [b, ref] of Object.entries(pose.bodies)) {
      const f = frames[b]!;
      const t = f.translation;
      track(
        worst.origin,
        Math.hypot(t.x - ref.origin[0], t.y - ref.origin[1], t.z - ref.origin[2]),
        `${b} at ${pose.label}`,
      );
      f.rotation.forEach((r, k) => {
        track(worst.rotation, Math.abs(r - ref.rotation[k]!), `${b} R[${k}] at ${pose.label}`);
      });
    }
    const report = poseReport(model, given);
    const bareReport = fm.wrapped.length > 0 ? poseReport(bare, given) : null;
    for (const m of model.muscles) {
      const ref = pose.muscles[m.name]!;
      const ours = report.muscles[m.name]!;
      track(worst.length, Math.abs(ours.length - ref.length), `${m.name} at ${pose.label}`);
      for (const c of fm.independent) {
        arms++;
        const e = Math.abs((ours.moment_arms[c] ?? 0) - (ref.moment_arms[c] ?? 0));
        track(worst.momentArm, e, `${m.name} about ${c} at ${pose.label}`);
      }
      if (bareReport && fm.wrapped.includes(m.name)) {
        const plain = pose.no_wrap![m.name]!;
        const b = bareReport.muscles[m.name]!;
        track(worst.bareLength, Math.abs(b.length - plain.length), `${m.name} at ${pose.label}`);
        for (const c of fm.independent) {
          const e = Math.abs((b.moment_arms[c] ?? 0) - (plain.moment_arms[c] ?? 0));
          track(worst.bareMomentArm, e, `${m.name} about ${c} at ${pose.label}`);
        }
      }
      for (const c of Object.keys(ours.moment_arms)) {
        if (!fm.independent.includes(c))
          track(worst.momentArm, Number.POSITIVE_INFINITY, `${m.name}: ${c} is dependent`);
      }
    }
  }
  return { model, worst, arms };
}

const mm = (x: number) => `${(x * 1e3).toPrecision(2)} mm`;

// The precision reached on every model (worst: lengths 1.2e-14 m, body origins 7e-15 m, rotations 1.4e-15, moment
// arms 5.8e-14 m, all on the scaled Rajagopal subject_walk_scaled), with a margin of about 5 (the issue asks for
// 0.5 mm on length and 1 mm on moment arms).
const TOLERANCE = { length: 5e-14, momentArm: 3e-13, frame: 5e-14 };
const MODELS = [
  'arm26.osim',
  'gait2354_simbody.osim',
  'Tug_of_War.osim',
  'Tug_of_War_Millard.osim',
  'gait2392_millard2012muscle.osim',
  'squatToStand_3dof9musc.osim',
  'Rajagopal_2015.osim',
  'subject_walk_scaled.osim',
  SYNTHETIC,
];

describe('geometry of OpenSim models vs OpenSim 4.6', () => {
  it('covers the five distributed models, three of opensim-core and the synthetic one', () => {
    expect(fixture.models.map((m) => m.model)).toEqual(MODELS);
  });

  for (const fm of fixture.models) {
    const { model, worst, arms } = compare(fm);
    const tol = TOLERANCE;
    describe(`${fm.model}: ${model.muscles.length} muscles x ${fm.poses.length} poses`, () => {
      it(`dependent coordinates follow their couplers: worst ${worst.coordinate.error.toExponential(1)} (${worst.coordinate.where || 'none'})`, () => {
        expect(worst.coordinate.error, worst.coordinate.where).toBeLessThanOrEqual(1e-14);
      });
      it(`body frames in ground: origin worst ${mm(worst.origin.error)}, rotation worst ${worst.rotation.error.toExponential(1)} (${worst.rotation.where})`, () => {
        expect(worst.origin.error, worst.origin.where).toBeLessThanOrEqual(tol.frame);
        expect(worst.rotation.error, worst.rotation.where).toBeLessThanOrEqual(tol.frame);
      });
      // A model without muscles (the OpenSense Rajagopal_2015) is checked for its joints and couplers alone.
      if (model.muscles.length > 0) {
        it(`MTU length: worst ${mm(worst.length.error)} (${worst.length.where})`, () => {
          expect(worst.length.error, worst.length.where).toBeLessThanOrEqual(tol.length);
        });
        it(`moment arms (${arms} values): worst ${mm(worst.momentArm.error)} (${worst.momentArm.where})`, () => {
          expect(worst.momentArm.error, worst.momentArm.where).toBeLessThanOrEqual(tol.momentArm);
        });
      }
      if (fm.wrapped.length > 0) {
        it(`wrapped muscles with their wrap objects inactive: length worst ${mm(worst.bareLength.error)}, moment arm worst ${mm(worst.bareMomentArm.error)}`, () => {
          expect(worst.bareLength.error, worst.bareLength.where).toBeLessThanOrEqual(tol.length);
          expect(worst.bareMomentArm.error, worst.bareMomentArm.where).toBeLessThanOrEqual(tol.momentArm);
        });
      }
    });
  }
});
