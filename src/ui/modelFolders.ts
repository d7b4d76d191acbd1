// How the panel files a loaded model's muscles: one folder per side and set of joints crossed ("Right: shoulder
// and elbow"), in the order of the model's joints, right before left before muscles of no side; and the
// files a user dropped or picked sorted into the model and its meshes.
import type { ModelInfo } from '../host/protocol.ts';

export interface ModelFolder {
  readonly id: string;
  readonly title: string;
  /** Muscle names in model order. */
  readonly muscles: readonly string[];
}

const SIDES = { r: 'Right', l: 'Left' } as const;

/** A joint's name for people: its side prefix or suffix dropped, underscores as spaces ("r_elbow" -> "elbow"). */
export function jointLabel(joint: string): string {
  const bare = joint.replace(/^[rl]_/i, '').replace(/_[rl]$/i, '');
  return bare.replace(/_/g, ' ').trim() || joint;
}

function listed(words: readonly string[]): string {
  return words.length <= 1 ? (words[0] ?? '') : `${words.slice(0, -1).join(', ')} and ${words.at(-1)}`;
}

export function modelFolderPlan(info: ModelInfo): ModelFolder[] {
  const jointOrder = new Map<string, number>();
  for (const c of info.coordinates) if (!jointOrder.has(c.joint)) jointOrder.set(c.joint, jointOrder.size);
  const groups = new Map<string, { side: 'r' | 'l' | null; joints: readonly string[]; muscles: string[] }>();
  for (const m of info.muscles) {
    const key = `${m.side ?? '-'}:${m.joints.join('+')}`;
    const g = groups.get(key) ?? { side: m.side, joints: m.joints, muscles: [] };
    g.muscles.push(m.name);
    groups.set(key, g);
  }
  const sideRank = (s: 'r' | 'l' | null) => (s === 'r' ? 0 : s === 'l' ? 1 : 2);
  const jointRank = (joints: readonly string[]) =>
    joints.length === 0 ? Number.MAX_SAFE_INTEGER : Math.min(...joints.map((j) => jointOrder.get(j) ?? 1e9));
  return [...groups.entries()]
    .sort(
      ([, a], [, b]) =>
        sideRank(a.side) - sideRank(b.side) ||
        jointRank(a.joints) - jointRank(b.joints) ||
        a.joints.length - b.joints.length,
    )
    .map(([id, g]) => {
      const crossed = g.joints.length === 0 ? 'no joint' : listed([...new Set(g.joints.map(jointLabel))]);
      const title =
        g.side === null ? crossed[0]!.toUpperCase() + crossed.slice(1) : `${SIDES[g.side]}: ${crossed}`;
      return { id, title, muscles: g.muscles };
    });
}

/** Extensions of the mesh files a model's <Mesh> elements may name that the app reads. */
export const MESH_EXTENSIONS = ['.vtp', '.obj', '.stl'] as const;

export interface SortedFiles<F> {
  /** The one .osim file, or null. */
  readonly model: F | null;
  /** Mesh files by their base name, lower case (a <mesh_file> names a file in the model's Geometry folder). */
  readonly meshes: ReadonlyMap<string, F>;
  /** What cannot be used, one line each (a second .osim, a file of another kind). */
  readonly problems: readonly string[];
}

/** The base name of a path ("arm26/Geometry/arm_r_humerus.vtp" -> "arm_r_humerus.vtp"), lower case. */
export function baseName(path: string): string {
  return (path.split(/[\\/]/).at(-1) ?? path).toLowerCase();
}

export function sortFiles<F>(files: readonly F[], pathOf: (f: F) => string): SortedFiles<F> {
  const models = files.filter((f) => pathOf(f).toLowerCase().endsWith('.osim'));
  const meshes = new Map<string, F>();
  const problems: string[] = [];
  if (models.length > 1) {
    problems.push(`${models.length} .osim files (${models.map(pathOf).join(', ')}): open one at a time`);
  }
  const others: string[] = [];
  for (const f of files) {
    const name = baseName(pathOf(f));
    if (name.endsWith('.osim')) continue;
    if (MESH_EXTENSIONS.some((e) => name.endsWith(e))) meshes.set(name, f);
    else others.push(pathOf(f));
  }
  if (others.length > 0) {
    problems.push(
      `not a model or a mesh (.osim, ${MESH_EXTENSIONS.join(', ')}): ${others.slice(0, 5).join(', ')}`,
    );
  }
  return { model: models.length === 1 ? models[0]! : null, meshes, problems };
}
