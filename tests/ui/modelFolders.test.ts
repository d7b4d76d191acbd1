import { describe, expect, it } from 'vitest';
import type { ModelInfo } from '../../src/host/protocol.ts';
import { baseName, jointLabel, modelFolderPlan, sortFiles } from '../../src/ui/modelFolders.ts';

const coordinate = (name: string, joint: string) => ({
  name,
  joint,
  motionType: 'rotational' as const,
  range: [-1, 1] as const,
  locked: false,
  dependent: false,
});

const info = (muscles: ModelInfo['muscles']): ModelInfo => ({
  name: 'm.osim',
  muscles,
  coordinates: [
    coordinate('hip_l', 'hip_l'),
    coordinate('r_shoulder_elev', 'r_shoulder'),
    coordinate('r_elbow_flex', 'r_elbow'),
    coordinate('x', 'slider'),
  ],
  bodies: [],
  actuators: [],
  muscleClasses: [],
  contactShapes: [],
  floats: false,
  pelvis: null,
  warnings: [],
});

describe('modelFolderPlan', () => {
  it("files arm26's muscles by side and the joints they cross, in the model's joint order", () => {
    const plan = modelFolderPlan(
      info([
        {
          name: 'TRIlong',
          label: 'TRIlong',
          side: 'r',
          joints: ['r_shoulder', 'r_elbow'],
          optimalFiberLength: 0.1,
        },
        { name: 'TRIlat', label: 'TRIlat', side: 'r', joints: ['r_elbow'], optimalFiberLength: 0.1 },
        {
          name: 'BIClong',
          label: 'BIClong',
          side: 'r',
          joints: ['r_shoulder', 'r_elbow'],
          optimalFiberLength: 0.1,
        },
        { name: 'glut_l', label: 'glut_l', side: 'l', joints: ['hip_l'], optimalFiberLength: 0.1 },
        { name: 'pull', label: 'pull', side: null, joints: ['slider'], optimalFiberLength: 0.1 },
        { name: 'idle', label: 'idle', side: null, joints: [], optimalFiberLength: 0.1 },
      ]),
    );
    expect(plan.map((f) => [f.title, f.muscles])).toEqual([
      ['Right: shoulder and elbow', ['TRIlong', 'BIClong']],
      ['Right: elbow', ['TRIlat']],
      ['Left: hip', ['glut_l']],
      ['Slider', ['pull']],
      ['No joint', ['idle']],
    ]);
    expect(new Set(plan.map((f) => f.id)).size).toBe(plan.length);
  });

  it('names joints for people', () => {
    expect(jointLabel('r_elbow')).toBe('elbow');
    expect(jointLabel('knee_l')).toBe('knee');
    expect(jointLabel('subtalar_joint')).toBe('subtalar joint');
  });
});

describe('sortFiles', () => {
  const path = (f: string) => f;
  it('finds the one model and its meshes by base name, whatever the folder', () => {
    const s = sortFiles(
      ['arm26/arm26.osim', 'arm26/Geometry/arm_r_Humerus.vtp', 'x/bone.STL', 'a.obj'],
      path,
    );
    expect(s.model).toBe('arm26/arm26.osim');
    expect([...s.meshes.keys()]).toEqual(['arm_r_humerus.vtp', 'bone.stl', 'a.obj']);
    expect(s.problems).toEqual([]);
  });

  it('says what it cannot use', () => {
    const s = sortFiles(['a.osim', 'b.osim', 'notes.txt'], path);
    expect(s.model).toBeNull();
    expect(s.problems).toEqual([
      '2 .osim files (a.osim, b.osim): open one at a time',
      'not a model or a mesh (.osim, .vtp, .obj, .stl): notes.txt',
    ]);
    expect(baseName('C:\\models\\Geometry\\Femur.vtp')).toBe('femur.vtp');
  });
});
