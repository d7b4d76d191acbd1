// The general construction's joints: each engine joint's two frames coincide at the initial pose (so the
// engine's angle is theta = f(q) from there), moving anchors are one point with no velocity along the
// motion, and what the construction cannot join is refused by name.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { solveTree } from '../../../src/model/kinematics/forward.ts';
import { jointTransform } from '../../../src/model/kinematics/joint.ts';
import { applyCouplers } from '../../../src/model/kinematics/tree.ts';
import * as m3 from '../../../src/model/math/mat3.ts';
import { compose, type Transform, transformPoint } from '../../../src/model/math/transform.ts';
import { vec3 } from '../../../src/model/math/vec3.ts';
import {
  describeMultibody,
  distanceFrames,
  type MultibodyLoop,
  movingAnchors,
  screwFrames,
} from '../../../src/model/multibody/description.ts';
import { parseOsim } from '../../../src/model/osim/parse.ts';
import type { AnyModel } from '../../../src/model/schema.ts';
import { loadFixtureModel } from '../../helpers/model.ts';

const PELVIS = ['pelvis_tilt', 'pelvis_list', 'pelvis_rotation', 'pelvis_tx', 'pelvis_ty', 'pelvis_tz'];

function poseIn(poses: readonly Transform[], b: number): Transform {
  return poses[b + 1]!;
}

describe('multibody description', () => {
  const model = loadFixtureModel('gait2354_simbody');

  it('makes gait2354 of spherical hips and back, moving-anchor knees and revolute ankles, subtalars and mtps', () => {
    const d = describeMultibody(model, { hold: PELVIS });
    expect(d.joints.map((j) => `${j.name}:${j.kind}${j.moving ? '*' : ''}`)).toEqual([
      'hip_r:spherical',
      'knee_r:revolute*',
      'ankle_r:revolute',
      'subtalar_r:revolute',
      'mtp_r:revolute',
      'hip_l:spherical',
      'knee_l:revolute*',
      'ankle_l:revolute',
      'subtalar_l:revolute',
      'mtp_l:revolute',
      'back:spherical',
    ]);
    expect(d.bodies.filter((b) => b.fixed).map((b) => b.name)).toEqual(['pelvis']);
    // Held root: no engine joint for it; free root: none either (the pelvis floats).
    const free = describeMultibody(model);
    expect(free.bodies.some((b) => b.fixed)).toBe(false);
    expect(free.joints.map((j) => j.name)).not.toContain('ground_pelvis');
  });

  it("puts each joint's two frames on one another at the initial pose, turned or not", () => {
    const initial = { hip_flexion_r: 0.4, knee_angle_r: -0.9, ankle_angle_l: 0.3, lumbar_bending: 0.2 };
    // hip_l with its rotation held turns about two axes: a universal joint.
    const d = describeMultibody(model, { hold: [...PELVIS, 'subtalar_angle_r', 'hip_rotation_l'], initial });
    expect(d.joints.find((j) => j.name === 'hip_l')!.kind).toBe('universal');
    const poses = solveTree(d.tree, d.initial).bodies;
    let worst = 0;
    for (const j of d.joints) {
      const a = compose(poseIn(poses, j.parent), j.frame1);
      const b = compose(poseIn(poses, j.child), j.frame2);
      worst = Math.max(
        worst,
        Math.hypot(
          a.translation.x - b.translation.x,
          a.translation.y - b.translation.y,
          a.translation.z - b.translation.z,
        ),
      );
      if (j.kind === 'spherical') continue;
      // theta = f(q): the frames differ by a turn of theta about x (revolute), nothing otherwise.
      const rel = m3.multiply(m3.transpose(a.rotation), b.rotation);
      const theta =
        j.kind === 'revolute'
          ? d.tree.joints[j.treeJoint]!.functions[j.axis]!.value(d.initial[j.coordinate]!)
          : 0;
      const want = m3.fromAxisAngle(vec3(1, 0, 0), theta);
      for (let i = 0; i < 9; i++) worst = Math.max(worst, Math.abs(rel[i]! - want[i]!));
    }
    expect(worst).toBeLessThan(1e-14);
  });

  it("keeps a moving knee's two anchors one point, at rest along the motion (the instantaneous centre)", () => {
    const d = describeMultibody(model, { hold: PELVIS });
    const knee = d.joints.find((j) => j.name === 'knee_r')!;
    const a = new Float64Array(6);
    const at = (knee_angle_r: number) => {
      const q = Float64Array.from(d.initial);
      q[knee.coordinate] = knee_angle_r;
      const poses = solveTree(d.tree, q).bodies;
      movingAnchors(knee, q, a);
      return {
        p1: transformPoint(poseIn(poses, knee.parent), vec3(a[0]!, a[1]!, a[2]!)),
        p2: transformPoint(poseIn(poses, knee.child), vec3(a[3]!, a[4]!, a[5]!)),
        poses,
        local: vec3(a[3]!, a[4]!, a[5]!),
      };
    };
    for (const q of [-1.9, -1.2, -0.5, -0.1, 0.1]) {
      const { p1, p2, local } = at(q);
      expect(Math.hypot(p1.x - p2.x, p1.y - p2.y, p1.z - p2.z)).toBeLessThan(1e-14);
      // The child's point at the centre does not move (to first order) as the knee turns.
      const h = 1e-6;
      const ahead = transformPoint(poseIn(at(q + h).poses, knee.child), local);
      const behind = transformPoint(poseIn(at(q - h).poses, knee.child), local);
      const speed = Math.hypot(ahead.x - behind.x, ahead.y - behind.y, ahead.z - behind.z) / (2 * h);
      expect(speed).toBeLessThan(1e-7);
    }
  });

  it("makes Rajagopal's walker knees screws whose frames sit on the instantaneous screw axis", () => {
    // The couplers dropped: the patellae then turn on their own coordinates (moving-anchor revolutes).
    const walk = loadFixtureModel('subject_walk_scaled');
    const uncoupled: AnyModel = { ...walk, constraints: [] };
    const d = describeMultibody(uncoupled, { hold: PELVIS });
    const kinds = new Map(d.joints.map((j) => [j.name, `${j.kind}${j.moving ? '*' : ''}`]));
    expect(kinds.get('walker_knee_r')).toBe('screw');
    expect(kinds.get('walker_knee_l')).toBe('screw');
    expect(kinds.get('patellofemoral_r')).toBe('revolute*');
    const knee = d.joints.find((j) => j.name === 'walker_knee_r')!;
    const tj = d.tree.joints[knee.treeJoint]!;
    for (const angle of [0, 0.4, 1.1, 2.3]) {
      const q = Float64Array.from(d.initial);
      q[knee.coordinate] = angle;
      const poses = solveTree(d.tree, q).bodies;
      const s = screwFrames(tj, knee, q)!;
      const a = compose(poseIn(poses, knee.parent), s.frame1);
      const b = compose(poseIn(poses, knee.child), s.frame2);
      let worst = Math.hypot(
        a.translation.x - b.translation.x,
        a.translation.y - b.translation.y,
        a.translation.z - b.translation.z,
      );
      for (let i = 0; i < 9; i++) worst = Math.max(worst, Math.abs(a.rotation[i]! - b.rotation[i]!));
      expect(worst).toBeLessThan(1e-14);
      // The frame's origin, a point of the tibia, moves along the frame's x axis only (by the pitch), and the
      // tibia turns about that axis.
      const h = 1e-6;
      const local = s.frame2.translation;
      const at = (x: number) => {
        const qq = Float64Array.from(q);
        qq[knee.coordinate] = x;
        return poseIn(solveTree(d.tree, qq).bodies, knee.child);
      };
      const ahead = transformPoint(at(angle + h), local);
      const behind = transformPoint(at(angle - h), local);
      const v = vec3(
        (ahead.x - behind.x) / (2 * h),
        (ahead.y - behind.y) / (2 * h),
        (ahead.z - behind.z) / (2 * h),
      );
      const x = vec3(a.rotation[0], a.rotation[3], a.rotation[6]);
      const along = v.x * x.x + v.y * x.y + v.z * x.z;
      expect(Math.hypot(v.x - along * x.x, v.y - along * x.y, v.z - along * x.z)).toBeLessThan(1e-8);
      expect(Math.abs(along / s.rate - s.pitch)).toBeLessThan(1e-8);
      // The walker knee's pitch stays under 2 mm/rad over its range (measured 1.72 at 0, 0.16 at 2.4).
      expect(Math.abs(s.pitch)).toBeLessThan(2e-3);
    }
  });

  it("makes Rajagopal's patellae followers of their knees, their mass folded into the femurs", () => {
    const walk = loadFixtureModel('subject_walk_scaled');
    const initial = { knee_angle_r: 0.9, knee_angle_l: 0.3 };
    const d = describeMultibody(walk, { hold: PELVIS, initial });
    expect(d.joints.map((j) => j.name)).not.toContain('patellofemoral_r');
    const index = (name: string) => d.bodies.findIndex((b) => b.name === name);
    const patella = d.bodies[index('patella_r')]!;
    const femur = d.bodies[index('femur_r')]!;
    expect(patella.follows).toBeGreaterThanOrEqual(0);
    expect(d.tree.couplers[patella.follows]!.name).toBe('patellofemoral_knee_angle_r_con');
    expect(patella.host).toBe(index('femur_r'));
    expect(femur.follows).toBe(-1);
    expect(femur.host).toBe(index('femur_r'));
    // The dependent coordinate follows the independent one given; the patella sits where that puts it.
    const beta = d.tree.coordinateIndex.get('knee_angle_r_beta')!;
    expect(d.initial[beta]).toBe(0.9);
    const own = walk.bodies.find((b) => b.name === 'femur_r')!;
    const p = walk.bodies.find((b) => b.name === 'patella_r')!;
    expect(femur.folded!.mass).toBe(p.mass);
    expect(femur.mass.mass).toBeCloseTo(own.mass + p.mass, 12);
    // The folded centre: the patella's centre of mass in the femur's frame at the initial pose.
    const com = transformPoint(patella.pose, vec3(...p.massCenter));
    const inFemur = transformPoint(
      { rotation: m3.transpose(femur.pose.rotation), translation: vec3(0, 0, 0) },
      vec3(
        com.x - femur.pose.translation.x,
        com.y - femur.pose.translation.y,
        com.z - femur.pose.translation.z,
      ),
    );
    expect(
      Math.hypot(
        inFemur.x - femur.folded!.com.x,
        inFemur.y - femur.folded!.com.y,
        inFemur.z - femur.folded!.com.z,
      ),
    ).toBeLessThan(1e-15);
  });

  it("carries welded bodies with nothing moving below them on their hosts (Rajagopal's feet and hands), mass folded", () => {
    const raj = loadFixtureModel('Rajagopal_2015');
    const d = describeMultibody(raj, { hold: PELVIS });
    const index = (name: string) => d.bodies.findIndex((b) => b.name === name);
    const welded = d.bodies.filter((b) => b.welded).map((b) => `${b.name}@${d.bodies[b.host]!.name}`);
    // subtalar and mtp locked, the wrists welds.
    expect(welded).toEqual([
      'calcn_r@talus_r',
      'toes_r@talus_r',
      'calcn_l@talus_l',
      'toes_l@talus_l',
      'hand_r@radius_r',
      'hand_l@radius_l',
    ]);
    expect(d.joints.map((j) => j.name)).not.toContain('subtalar_r');
    expect(d.joints.map((j) => j.name)).not.toContain('mtp_r');
    expect(d.joints.map((j) => j.name)).not.toContain('radius_hand_r');
    const mass = (name: string) => raj.bodies.find((b) => b.name === name)!.mass;
    const talus = d.bodies[index('talus_r')]!;
    expect(talus.mass.mass).toBeCloseTo(mass('talus_r') + mass('calcn_r') + mass('toes_r'), 12);
    expect(talus.folded!.mass).toBeCloseTo(mass('calcn_r') + mass('toes_r'), 12);
    // Moving toes (subject_walk_scaled's mtp is free): the subtalar weld stays an engine joint they hang from.
    const walk = describeMultibody(loadFixtureModel('subject_walk_scaled'), { hold: PELVIS });
    expect(walk.bodies.find((b) => b.name === 'calcn_r')!.welded).toBe(false);
    expect(walk.joints.find((j) => j.name === 'subtalar_r')!.kind).toBe('fixed');
    // A welded body may be massless: it adds nothing to its host.
    const light: AnyModel = {
      ...raj,
      bodies: raj.bodies.map((b) => (b.name === 'toes_r' ? { ...b, mass: 0 } : b)),
    };
    const dl = describeMultibody(light, { hold: PELVIS });
    expect(dl.bodies[index('talus_r')]!.mass.mass).toBeCloseTo(mass('talus_r') + mass('calcn_r'), 12);
  });

  it("aims a distance loop's frames along the line between its points, where the step will end", () => {
    const loop: MultibodyLoop = {
      name: 'rod',
      kind: 'distance',
      body1: 0,
      body2: -1,
      frame1: { rotation: m3.IDENTITY, translation: vec3(0.1, 0.02, 0) },
      frame2: { rotation: m3.IDENTITY, translation: vec3(0.5, 0.3, 0.1) },
      distance: 0.4,
    };
    // Body 0 at (0.2, 0, 0), turned 0.5 rad about z; ground holds the other point.
    const c = Math.cos(0.25);
    const sn = Math.sin(0.25);
    const poses = Float64Array.of(0.2, 0, 0, 0, 0, sn, c);
    const body: Transform = { rotation: m3.fromAxisAngle(vec3(0, 0, 1), 0.5), translation: vec3(0.2, 0, 0) };
    const inGround = (f: { frame1: Transform; frame2: Transform }) => ({
      one: compose(body, f.frame1),
      two: f.frame2,
    });
    const p1 = transformPoint(body, loop.frame1.translation);
    const p2 = loop.frame2.translation;
    const gap = Math.hypot(p2.x - p1.x, p2.y - p1.y, p2.z - p1.z);
    // At rest: frame1's x along p2 - p1, its origin 0.4 m from p1, so the locked translation (frame2's origin
    // along frame1's x) is the points' distance less 0.4, and none across.
    const rest = inGround(distanceFrames(loop, poses, new Float64Array(6), 0.002)!);
    const x = vec3(rest.one.rotation[0]!, rest.one.rotation[3]!, rest.one.rotation[6]!);
    const d = vec3(
      rest.two.translation.x - rest.one.translation.x,
      rest.two.translation.y - rest.one.translation.y,
      rest.two.translation.z - rest.one.translation.z,
    );
    expect(x.x * d.x + x.y * d.y + x.z * d.z).toBeCloseTo(gap - 0.4, 15);
    expect(Math.hypot(d.x, d.y, d.z)).toBeCloseTo(Math.abs(gap - 0.4), 15);
    // frame2 in the same orientation as frame1.
    for (let k = 0; k < 9; k++) expect(rest.two.rotation[k]!).toBeCloseTo(rest.one.rotation[k]!, 15);
    // Moving (body 0 at 1 m/s along y, turning at 2 rad/s about z), x is the line at the step's end in body 0
    // turned on by its turn: in ground, along p2 - (p1 + v1 dt), v1 = v + w x (p1 - origin).
    const dt = 0.01;
    const v = Float64Array.of(0, 1, 0, 0, 0, 2);
    const moving = distanceFrames(loop, poses, v, dt)!;
    const turned: Transform = { ...body, rotation: m3.fromAxisAngle(vec3(0, 0, 1), 0.5 + 2 * dt) };
    const r = vec3(p1.x - 0.2, p1.y, p1.z);
    const v1 = vec3(-2 * r.y, 1 + 2 * r.x, 0);
    const e = vec3(p2.x - p1.x - v1.x * dt, p2.y - p1.y - v1.y * dt, p2.z - p1.z);
    const n = Math.hypot(e.x, e.y, e.z);
    const axis = compose(turned, moving.frame1).rotation;
    expect(axis[0]!).toBeCloseTo(e.x / n, 14);
    expect(axis[3]!).toBeCloseTo(e.y / n, 14);
    expect(axis[6]!).toBeCloseTo(e.z / n, 14);
    // Where the points coincide there is no line.
    expect(distanceFrames({ ...loop, frame2: { ...loop.frame2, translation: p1 } }, poses, v, dt)).toBeNull();
  });

  it('folds a massless weld with moving bodies below into its host, the joints below hung from the host', () => {
    // opensim-core's PushUpToesOnGroundExactConstraints: massless clavicles and scapulae welded between the thorax
    // and the shoulders' universal joints; a massless radius on its pin carrying the lunate (a locked wrist).
    const file = fileURLToPath(
      new URL('../../fixtures/opensim/loops/PushUpToesOnGroundExactConstraints.osim', import.meta.url),
    );
    const push = parseOsim(readFileSync(file, 'utf8'), 'PushUpToesOnGroundExactConstraints.osim');
    const d = describeMultibody(push);
    const index = (name: string) => d.bodies.findIndex((b) => b.name === name);
    for (const name of ['clavicle_r', 'scapula_r', 'clavicle_l', 'scapula_l']) {
      expect(d.bodies[index(name)]!.welded).toBe(true);
      expect(d.bodies[index(name)]!.host).toBe(index('thorax'));
    }
    const shoulder = d.joints.find((j) => j.name === 'shoulder_r')!;
    expect(shoulder.kind).toBe('universal');
    expect(shoulder.parent).toBe(index('scapula_r'));
    expect(shoulder.engineParent).toBe(index('thorax'));
    // frame1 put on the thorax by the welds coincides with frame2 on the humerus at the initial pose.
    const poses = solveTree(d.tree, d.initial).bodies;
    const a = compose(compose(poseIn(poses, index('thorax')), shoulder.parentInHost!), shoulder.frame1);
    const b = compose(poseIn(poses, index('humerus_r')), shoulder.frame2);
    for (let k = 0; k < 9; k++) expect(a.rotation[k]!).toBeCloseTo(b.rotation[k]!, 12);
    expect(a.translation.x).toBeCloseTo(b.translation.x, 12);
    expect(a.translation.y).toBeCloseTo(b.translation.y, 12);
    expect(a.translation.z).toBeCloseTo(b.translation.z, 12);
    const lunate = push.bodies.find((x) => x.name === 'lunate_r')!.mass;
    expect(d.bodies[index('radius_r')]!.mass.mass).toBeCloseTo(lunate, 12);
    expect(d.bodies.every((x) => x.floor === 0)).toBe(true);
    // A joint whose parent is its own engine body hangs from it.
    const knee = d.joints.find((j) => j.name === 'knee_r')!;
    expect([knee.engineParent, knee.parentInHost]).toEqual([knee.parent, null]);
  });

  it("makes a 2D model's root planar (leg6dof9musc, an OpenSim 2 file), its frames in one plane with the turn axis normal", () => {
    const file = fileURLToPath(new URL('../../fixtures/opensim/legacy/leg6dof9musc.osim', import.meta.url));
    const leg = parseOsim(readFileSync(file, 'utf8'), 'leg6dof9musc.osim');
    const d = describeMultibody(leg, { initial: { pelvis_tilt: 0.3, pelvis_tx: 0.2 } });
    const root = d.joints.find((j) => j.name === 'ground_pelvis')!;
    expect(root.kind).toBe('planar');
    // Both frames turn z onto the joint's rotation axis (z of the ground here) and their origins differ in x-y.
    const r1 = root.frame1.rotation;
    expect([r1[2], r1[5], r1[8]]).toEqual([0, 0, 1]);
    const pelvis = poseIn(solveTree(d.tree, d.initial).bodies, 0);
    const inGround = compose(pelvis, root.frame2);
    expect(inGround.rotation[8]).toBeCloseTo(1, 15);
    expect(inGround.translation.z - root.frame1.translation.z).toBeCloseTo(0, 15);
    // Held, the root has no engine joint (fixed); a PlanarJoint of the same plane is planar too.
    expect(
      describeMultibody(leg, { hold: ['pelvis_tilt', 'pelvis_tx', 'pelvis_ty'] }).joints[0]!.kind,
    ).not.toBe('planar');
    const mobilizer: AnyModel = {
      ...leg,
      joints: leg.joints.map((j) =>
        j.name === 'ground_pelvis'
          ? {
              name: j.name,
              type: 'PlanarJoint',
              parent: j.parent,
              child: j.child,
              parentFrame: j.parentFrame,
              childFrame: j.childFrame,
              coordinates: ['pelvis_tilt', 'pelvis_tx', 'pelvis_ty'],
            }
          : j,
      ),
    };
    expect(describeMultibody(mobilizer).joints.find((j) => j.name === 'ground_pelvis')!.kind).toBe('planar');
    // Translations not normal to the turn: no plane, refused by name.
    const skew: AnyModel = {
      ...leg,
      joints: leg.joints.map((j) =>
        j.name === 'ground_pelvis' && j.type === 'CustomJoint'
          ? {
              ...j,
              spatialTransform: j.spatialTransform.map((a) =>
                a.name === 'translation2' ? { ...a, axis: [0, 1, 0.1] as [number, number, number] } : a,
              ),
            }
          : j,
      ),
    };
    expect(() => describeMultibody(skew)).toThrow(
      /joint ground_pelvis: its free coordinates \(pelvis_tilt, pelvis_tx, pelvis_ty\) move 1 rotation and 2 translation axes/,
    );
  });

  it('refuses a joint it cannot join, naming it, and a massless moving body', () => {
    // One rotation (about y) and two translations, one of them along the rotation axis: no plane's motion.
    expect(() => describeMultibody(model, { hold: ['pelvis_tilt', 'pelvis_list', 'pelvis_tx'] })).toThrow(
      /joint ground_pelvis: its free coordinates \(pelvis_rotation, pelvis_ty, pelvis_tz\) move 1 rotation and 2 translation axes/,
    );
    // One rotation and three translations: a floating hinge.
    const hinged = describeMultibody(model, { hold: ['pelvis_tilt', 'pelvis_list'] });
    expect(hinged.joints.find((j) => j.name === 'ground_pelvis')!.kind).toBe('floatingHinge');
    // Three rotations and two translations: a ball in the plane of the translations.
    const inPlane = describeMultibody(model, { hold: ['pelvis_tx'] });
    expect(inPlane.joints.find((j) => j.name === 'ground_pelvis')!.kind).toBe('ballInPlane');
    const light: AnyModel = {
      ...model,
      bodies: model.bodies.map((b) => (b.name === 'toes_r' ? { ...b, mass: 0 } : b)),
    };
    expect(() => describeMultibody(light, { hold: PELVIS })).toThrow(
      /body toes_r has no mass and moves \(joint mtp_r\), and it carries no body: its mass matrix is singular/,
    );
    expect(() => describeMultibody(model, { hold: ['nope'] })).toThrow(/hold: unknown coordinate nope/);
    // A knee whose rotations follow knee_angle_r squared: at 0 it does not turn, so it has no screw axis.
    const square = { type: 'polynomial' as const, coefficients: [1, 0, 0] };
    const flat: AnyModel = {
      ...model,
      joints: model.joints.map((j) =>
        j.name === 'knee_r' && j.type === 'CustomJoint'
          ? {
              ...j,
              spatialTransform: j.spatialTransform.map((a, i) =>
                i < 2 ? { ...a, coordinates: ['knee_angle_r'], function: square } : a,
              ),
            }
          : j,
      ),
    };
    expect(() => describeMultibody(flat, { hold: PELVIS, initial: { knee_angle_r: 0 } })).toThrow(
      /joint knee_r: it does not turn at knee_angle_r = 0 \(its rotations' rates are all 0 there\)/,
    );
    const coupled: AnyModel = {
      ...model,
      constraints: [
        {
          name: 'tied',
          independent: 'knee_angle_r',
          dependent: 'ankle_angle_r',
          function: { type: 'linear', coefficients: [0.5, 0] },
          scaleFactor: 1,
        },
      ],
    };
    // The talus follows the knee through the coupler; the subtalar joint would turn on its own on it.
    expect(() => describeMultibody(coupled, { hold: PELVIS })).toThrow(
      /joint subtalar_r: its parent talus_r follows CoordinateCouplerConstraint tied, and a joint moving on its own on such a body is not simulated/,
    );
    expect(() => describeMultibody(coupled, { hold: [...PELVIS, 'ankle_angle_r'] })).toThrow(
      /coordinate ankle_angle_r is held but follows CoordinateCouplerConstraint tied: hold knee_angle_r instead/,
    );
    const walk = loadFixtureModel('subject_walk_scaled');
    expect(() => describeMultibody(walk, { initial: { knee_angle_r_beta: 0.3 } })).toThrow(
      /initial pose: knee_angle_r_beta follows CoordinateCouplerConstraint patellofemoral_knee_angle_r_con \(give knee_angle_r\)/,
    );
    // A joint whose one coordinate follows a coupler of another joint's coordinate while its others move freely.
    const mixed: AnyModel = {
      ...model,
      constraints: [
        { ...coupled.constraints![0]!, independent: 'knee_angle_r', dependent: 'hip_adduction_r' },
      ],
    };
    expect(() => describeMultibody(mixed, { hold: PELVIS })).toThrow(
      /joint hip_r: hip_adduction_r follows CoordinateCouplerConstraint tied of knee_angle_r, a coordinate of another joint, while hip_flexion_r moves on its own in this one/,
    );
    // Coupled to the joint's own coordinate, the hip is that coordinate's and rotation's motion: three rotation
    // axes of two coordinates, which no engine joint makes.
    const own: AnyModel = {
      ...model,
      constraints: [
        { ...coupled.constraints![0]!, independent: 'hip_flexion_r', dependent: 'hip_adduction_r' },
      ],
    };
    expect(() => describeMultibody(own, { hold: PELVIS })).toThrow(
      /joint hip_r: its free coordinates \(hip_flexion_r, hip_rotation_r\) move 3 rotation and 0 translation axes/,
    );
  });

  it('joins a knee whose translations follow couplers of its angle as the written-out knee', () => {
    // opensim-core's PathOnConstrainedBodyMomentArmTest: tib_tx_r and tib_ty_r are coordinates of knee_r tied to
    // knee_angle_r by CoordinateCouplerConstraints; the patella follows couplers of knee_angle_r too.
    const model = loadFixtureModel('PathOnConstrainedBodyMomentArmTest');
    const d = describeMultibody(model);
    const knee = d.joints.find((j) => j.name === 'knee_r')!;
    expect(knee.kind).toBe('revolute');
    expect(knee.moving).toBe(true);
    expect(d.tree.coordinates[knee.coordinate]).toBe('knee_angle_r');
    // The engine's motion: the translations as functions of the knee angle, the coupler's spline through the
    // axis's function, equal to the model's own joint once the couplers set tib_tx_r and tib_ty_r.
    const tree = d.tree;
    const j = tree.joints[knee.treeJoint]!;
    const q = Float64Array.from(tree.defaults);
    for (const angle of [-1.9, -1.2, -0.4, 0, 0.15]) {
      q[knee.coordinate] = angle;
      applyCouplers(tree.couplers, q);
      const a = jointTransform(j, q);
      const b = jointTransform(knee.motion, q);
      expect(b.translation.x).toBe(a.translation.x);
      expect(b.translation.y).toBe(a.translation.y);
      expect(b.rotation).toEqual(a.rotation);
      // d/dq of the folded translation against a central difference of the model's own.
      const h = 1e-6;
      const at = (x: number) => {
        const r = Float64Array.from(q);
        r[knee.coordinate] = x;
        applyCouplers(tree.couplers, r);
        return jointTransform(j, r).translation.y;
      };
      const ty = knee.motion.coordinates.indexOf(knee.coordinate, 3);
      expect(ty).toBeGreaterThanOrEqual(3);
      const slope = (at(angle + h) - at(angle - h)) / (2 * h);
      const rates = knee.motion.functions.map((f, i) =>
        knee.motion.coordinates[i] === knee.coordinate ? f.derivative(angle) : 0,
      );
      const dy = rates.reduce((sum, r, i) => sum + (i >= 3 ? r * knee.motion.axes[i]!.y : 0), 0);
      expect(Math.abs(dy - slope)).toBeLessThan(1e-8);
    }
    expect(d.bodies.find((b) => b.name === 'patella_r')!.follows).toBeGreaterThanOrEqual(0);
  });
});
