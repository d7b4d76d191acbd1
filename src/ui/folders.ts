// How the panel files the muscles: a folder per leg side and function (the first of the muscle's gait2392
// groups), the trunk in one folder; and each muscle's mirror on the other side.
import type { Model, MuscleGroup } from '../model/schema.ts';

export type FolderId = string;

export interface FolderPlan {
  readonly id: FolderId;
  /** Top-level folder title ("Right leg", "Left leg", "Trunk"). */
  readonly region: string;
  /** Folder title inside the region ("Knee flexors"). */
  readonly title: string;
  /** Muscle ids in model order. */
  readonly muscles: readonly string[];
}

/** Titles by first group; hip internal and external rotators share one folder. */
const TITLES: Readonly<Record<MuscleGroup, string>> = {
  hip_flexor: 'Hip flexors',
  hip_extensor: 'Hip extensors',
  hip_abductor: 'Hip abductors',
  hip_adductor: 'Hip adductors',
  hip_internal_rotator: 'Hip rotators',
  hip_external_rotator: 'Hip rotators',
  knee_flexor: 'Knee flexors',
  knee_extensor: 'Knee extensors',
  ankle_plantarflexor: 'Ankle plantarflexors',
  ankle_dorsiflexor: 'Ankle dorsiflexors',
  ankle_invertor: 'Ankle invertors',
  ankle_evertor: 'Ankle evertors',
  back_extensor: 'Trunk',
  back_flexor: 'Trunk',
  back_lateral_bender: 'Trunk',
  back_rotator: 'Trunk',
};

const TRUNK: readonly MuscleGroup[] = ['back_extensor', 'back_flexor', 'back_lateral_bender', 'back_rotator'];
const FOLDER_ORDER = [
  'Hip flexors',
  'Hip extensors',
  'Hip abductors',
  'Hip adductors',
  'Hip rotators',
  'Knee flexors',
  'Knee extensors',
  'Ankle plantarflexors',
  'Ankle dorsiflexors',
  'Ankle invertors',
  'Ankle evertors',
];

/** The panel's folders, legs first (right, left), then the trunk; empty folders are left out. */
export function folderPlan(model: Model): FolderPlan[] {
  const plans: FolderPlan[] = [];
  for (const side of ['r', 'l'] as const) {
    const region = side === 'r' ? 'Right leg' : 'Left leg';
    for (const title of FOLDER_ORDER) {
      const muscles = model.muscles
        .filter((m) => m.side === side && !TRUNK.includes(m.groups[0]!) && TITLES[m.groups[0]!] === title)
        .map((m) => m.name);
      if (muscles.length > 0) plans.push({ id: `${side}:${title}`, region, title, muscles });
    }
  }
  const trunk = model.muscles.filter((m) => TRUNK.includes(m.groups[0]!)).map((m) => m.name);
  if (trunk.length > 0) plans.push({ id: 'trunk', region: 'Trunk', title: 'Trunk', muscles: trunk });
  return plans;
}

/** The same muscle on the other side (gait2392 names end in _r / _l), or null if the model has none. */
export function mirrorOf(name: string, known: ReadonlySet<string>): string | null {
  const m = /^(.*)_([rl])$/.exec(name);
  if (!m) return null;
  const other = `${m[1]}_${m[2] === 'r' ? 'l' : 'r'}`;
  return known.has(other) ? other : null;
}
