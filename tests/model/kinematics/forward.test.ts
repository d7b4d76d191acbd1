import { describe, expect, it } from 'vitest';
import { SimmSpline } from '../../../src/model/function/simmSpline.ts';
import { forwardKinematics, solveTree } from '../../../src/model/kinematics/forward.ts';
import { coordinateMotions, pointRate } from '../../../src/model/kinematics/jacobian.ts';
import { coordinateVector, kinematicTree } from '../../../src/model/kinematics/tree.ts';
import * as m3 from '../../../src/model/math/mat3.ts';
import { compose, inverse, transformPoint, transformVector } from '../../../src/model/math/transform.ts';
import { dot, normalize, sub, vec3 } from '../../../src/model/math/vec3.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();

// Measured with OpenSim 4.6 (/work/.venv-osim): Model(gait2392_thelen2003muscle.osim), these coordinate
// values set with Coordinate.setValue, realizePosition, then Body.getTransformInGround(state) -> p and R.
const OPENSIM_Q = {
  pelvis_tilt: 0.3,
  pelvis_list: -0.2,
  pelvis_rotation: 0.5,
  pelvis_tx: 0.1,
  pelvis_ty: 0.9,
  pelvis_tz: -0.2,
  hip_flexion_r: 0.6,
  hip_adduction_r: -0.15,
  hip_rotation_r: 0.25,
  knee_angle_r: -1.0,
  ankle_angle_r: 0.3,
  subtalar_angle_r: -0.2,
  mtp_angle_r: 0.4,
  lumbar_extension: -0.3,
  lumbar_bending: 0.1,
  lumbar_rotation: 0.2,
};
const OPENSIM_POSES: Record<string, { p: number[]; R: number[][] }> = {
  pelvis: {
    p: [0.1, 0.9, -0.2],
    R: [
      [0.8665341013181507, -0.2896294776255155, 0.406489135086186],
      [0.16835030129256734, 0.9362933635841991, 0.308241647677416],
      [-0.4698689469495153, -0.1986693307950612, 0.8600893382050472],
    ],
  },
  femur_r: {
    p: [0.09182239028754988, 0.8519468199467641, -0.08183076294499428],
    R: [
      [0.4619845755863274, -0.7808901708711015, 0.42045308056574227],
      [0.5464024465258847, 0.6240256483126483, 0.558602145250541],
      [-0.6985804308387465, -0.0283289831247166, 0.7149705241226879],
    ],
  },
  tibia_r: {
    p: [0.40974017619190306, 0.6014859888696836, -0.07310530520892883],
    R: [
      [0.906707752574519, -0.033170144166736804, 0.42045308056574227],
      [-0.22987697504110177, 0.7969443014837649, 0.558602145250541],
      [-0.35360660028797175, -0.6031413780105888, 0.7149705241226879],
    ],
  },
  talus_r: {
    p: [0.42400333818359986, 0.2587999392316647, 0.18624548733562435],
    R: [
      [0.8767245117495978, -0.30959871821952034, 0.36810700098512],
      [0.03768651580466803, 0.8071690158333473, 0.5891162078954622],
      [-0.4795141885533043, -0.502619949420489, 0.7193325582931799],
    ],
  },
  calcn_r: {
    p: [0.397148557422683, 0.2277670280081942, 0.2364134150512405],
    R: [
      [0.9032278448428743, -0.3765360843295016, 0.2059126938736489],
      [0.1341167924732957, 0.7034258133651069, 0.6980005809942513],
      [-0.4076667097975646, -0.6028372104386424, 0.6858535932933387],
    ],
  },
  toes_r: {
    p: [0.5596211539586314, 0.251094099503163, 0.16546900364107003],
    R: [
      [0.7289586089522516, -0.6796858018028987, 0.08152642063741763],
      [0.3240076422026331, 0.4474765271161903, 0.8335369250815009],
      [-0.6030243728313883, -0.5811987340897983, 0.5464152608261661],
    ],
  },
  torso: {
    p: [-0.010864786429217274, 0.9593550337919508, -0.1688757475019813],
    R: [
      [0.8144530065385088, 0.020068918073732095, 0.5798823489879074],
      [-0.1557574858919694, 0.9702817497395109, 0.18518350820482313],
      [-0.5589328275642758, -0.24114428181025283, 0.7933747724885264],
    ],
  },
};

function spatialAxis(joint: string, axis: string) {
  const t = model.joints.find((j) => j.name === joint)!.spatialTransform.find((a) => a.name === axis)!;
  return t;
}

describe('forward kinematics', () => {
  it('matches OpenSim 4.6 body poses along the right leg and the torso', () => {
    const poses = forwardKinematics(model, OPENSIM_Q);
    for (const [body, ref] of Object.entries(OPENSIM_POSES)) {
      const pose = poses[body]!;
      const p = [pose.translation.x, pose.translation.y, pose.translation.z];
      p.forEach((v, i) => {
        expect(v, `${body} p[${i}]`).toBeCloseTo(ref.p[i]!, 13);
      });
      ref.R.flat().forEach((v, i) => {
        expect(pose.rotation[i], `${body} R[${i}]`).toBeCloseTo(v, 13);
      });
    }
  });

  it('puts ground at the origin and uses each coordinate default when missing', () => {
    const poses = forwardKinematics(model, {});
    expect(poses.ground!.translation).toEqual({ x: 0, y: 0, z: 0 });
    const ty = model.coordinates.find((c) => c.name === 'pelvis_ty')!.defaultValue;
    expect(poses.pelvis!.translation.y).toBeCloseTo(ty, 15);
    expect(() => forwardKinematics(model, { no_such_coordinate: 1 })).toThrow(/unknown coordinate/);
  });

  it('moves the tibia origin along the knee translation splines, in the femur frame', () => {
    const tx = spatialAxis('knee_r', 'translation1');
    const ty = spatialAxis('knee_r', 'translation2');
    if (tx.function.type !== 'simmSpline' || ty.function.type !== 'simmSpline')
      throw new Error('knee splines');
    const sx = new SimmSpline(tx.function.x, tx.function.y);
    const sy = new SimmSpline(ty.function.x, ty.function.y);
    for (const knee of [-2.0, -1.0, -0.3, 0, 0.15]) {
      const poses = forwardKinematics(model, { knee_angle_r: knee, hip_flexion_r: 0.4 });
      const inFemur = transformPoint(inverse(poses.femur_r!), poses.tibia_r!.translation);
      expect(inFemur.x).toBeCloseTo(sx.value(knee), 14);
      expect(inFemur.y).toBeCloseTo(sy.value(knee), 14);
      expect(inFemur.z).toBeCloseTo(0, 14);
    }
    // OpenSim 4.6: tibia_r.findStationLocationInAnotherFrame(state, (0, 0, 0), femur_r) at the pose above.
    const poses = forwardKinematics(model, OPENSIM_Q);
    const inFemur = transformPoint(inverse(poses.femur_r!), poses.tibia_r!.translation);
    expect(inFemur.x).toBeCloseTo(0.003925268508418527, 14);
    expect(inFemur.y).toBeCloseTo(-0.40480003999257286, 14);
  });

  it('turns the talus about the oblique ankle axis, which stays put in the tibia frame', () => {
    const axisTuple = spatialAxis('ankle_r', 'rotation1').axis;
    const axis = normalize(vec3(...axisTuple));
    const a0 = forwardKinematics(model, { ankle_angle_r: 0 });
    for (const ankle of [-0.6, 0.25, 0.9]) {
      const poses = forwardKinematics(model, { ankle_angle_r: ankle });
      // Talus orientation relative to the tibia (both offset frames are unrotated in gait2392).
      const rel = m3.multiply(m3.transpose(poses.tibia_r!.rotation), poses.talus_r!.rotation);
      const expected = m3.fromAxisAngle(axis, ankle);
      rel.forEach((v, i) => {
        expect(v).toBeCloseTo(expected[i]!, 14);
      });
      // The axis, carried into ground, is the same at every angle; the talus origin stays on it.
      const axisInGround = transformVector(poses.tibia_r!, axis);
      const axisAtZero = transformVector(a0.tibia_r!, axis);
      expect(dot(axisInGround, axisAtZero)).toBeCloseTo(1, 14);
      expect(dot(transformVector(poses.talus_r!, axis), axisInGround)).toBeCloseTo(1, 14);
      expect(poses.talus_r!.translation.y).toBeCloseTo(a0.talus_r!.translation.y, 14);
    }
  });
});

describe('coordinate motions (the analytic Jacobian)', () => {
  it('equal central differences of forward kinematics for every coordinate', () => {
    const tree = kinematicTree(model);
    const q = coordinateVector(tree, OPENSIM_Q);
    const poses = solveTree(tree, q);
    const local = vec3(0.03, -0.1, 0.02);
    const h = 1e-6;
    tree.coordinates.forEach((name, c) => {
      const motions = coordinateMotions(tree, poses, q, c);
      tree.bodies.forEach((body, b) => {
        const at = transformPoint(poses.bodies[b]!, local);
        const rate = pointRate(tree, motions, b, at);
        const plus = Float64Array.from(q);
        const minus = Float64Array.from(q);
        plus[c] = plus[c]! + h;
        minus[c] = minus[c]! - h;
        const pp = transformPoint(solveTree(tree, plus).bodies[b]!, local);
        const pm = transformPoint(solveTree(tree, minus).bodies[b]!, local);
        const fd = sub(pp, pm);
        expect(rate.x, `${body} d/d${name}`).toBeCloseTo(fd.x / (2 * h), 8);
        expect(rate.y, `${body} d/d${name}`).toBeCloseTo(fd.y / (2 * h), 8);
        expect(rate.z, `${body} d/d${name}`).toBeCloseTo(fd.z / (2 * h), 8);
      });
    });
  });

  it('compose body poses as parent * X_PF * X_FM * inverse(X_BM)', () => {
    const poses = forwardKinematics(model, OPENSIM_Q);
    // The ankle's parent frame sits 0.43 m down the tibia: the talus origin is there in the tibia frame.
    const talusInTibia = compose(inverse(poses.tibia_r!), poses.talus_r!).translation;
    const offset = model.joints.find((j) => j.name === 'ankle_r')!.parentFrame.translation;
    expect(talusInTibia.x).toBeCloseTo(offset[0], 14);
    expect(talusInTibia.y).toBeCloseTo(offset[1], 14);
    expect(talusInTibia.z).toBeCloseTo(offset[2], 14);
  });
});
