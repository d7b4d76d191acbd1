// Readable names, sides and functional groups of gait2392's muscles (other models' muscles keep their own names).
import type { MuscleGroup, Side } from '../schema.ts';
import { OsimError } from './xml.ts';

interface BaseInfo {
  name: string;
  /** The primary function, the UI's folder (the first entry of Muscle.groups). */
  primary: MuscleGroup;
}

// Primary groups from anatomy; gait2392's muscles follow Delp et al. 1990 (IEEE TBME 37:757).
const BASES: Record<string, BaseInfo> = {
  glut_med1: { name: 'Gluteus medius 1', primary: 'hip_abductor' },
  glut_med2: { name: 'Gluteus medius 2', primary: 'hip_abductor' },
  glut_med3: { name: 'Gluteus medius 3', primary: 'hip_abductor' },
  glut_min1: { name: 'Gluteus minimus 1', primary: 'hip_abductor' },
  glut_min2: { name: 'Gluteus minimus 2', primary: 'hip_abductor' },
  glut_min3: { name: 'Gluteus minimus 3', primary: 'hip_abductor' },
  // Hamstrings cross hip and knee; filed together under knee flexion, where a user looks for them
  // (the model also lists semimem/semiten/bifemlh as hip extensors and adductors).
  semimem: { name: 'Semimembranosus', primary: 'knee_flexor' },
  semiten: { name: 'Semitendinosus', primary: 'knee_flexor' },
  bifemlh: { name: 'Biceps femoris long head', primary: 'knee_flexor' },
  bifemsh: { name: 'Biceps femoris short head', primary: 'knee_flexor' },
  // Sartorius flexes, abducts and externally rotates the hip and flexes the knee; hip flexion is its largest
  // moment arm in Delp 1990.
  sar: { name: 'Sartorius', primary: 'hip_flexor' },
  // Adductor longus also flexes (and in the model extends) the hip; adduction is what it is named for.
  add_long: { name: 'Adductor longus', primary: 'hip_adductor' },
  add_brev: { name: 'Adductor brevis', primary: 'hip_adductor' },
  add_mag1: { name: 'Adductor magnus 1', primary: 'hip_adductor' },
  add_mag2: { name: 'Adductor magnus 2', primary: 'hip_adductor' },
  add_mag3: { name: 'Adductor magnus 3', primary: 'hip_adductor' },
  // Tensor fasciae latae abducts with gluteus medius/minimus through the iliotibial tract; also flexes and
  // internally rotates the hip.
  tfl: { name: 'Tensor fasciae latae', primary: 'hip_abductor' },
  // Pectineus and gracilis belong to the medial (adductor) compartment of the thigh.
  pect: { name: 'Pectineus', primary: 'hip_adductor' },
  grac: { name: 'Gracilis', primary: 'hip_adductor' },
  glut_max1: { name: 'Gluteus maximus 1', primary: 'hip_extensor' },
  glut_max2: { name: 'Gluteus maximus 2', primary: 'hip_extensor' },
  glut_max3: { name: 'Gluteus maximus 3', primary: 'hip_extensor' },
  iliacus: { name: 'Iliacus', primary: 'hip_flexor' },
  psoas: { name: 'Psoas', primary: 'hip_flexor' },
  quad_fem: { name: 'Quadratus femoris', primary: 'hip_external_rotator' },
  gem: { name: 'Gemelli', primary: 'hip_external_rotator' },
  // Piriformis is a short external rotator (the model also lists it as an abductor).
  peri: { name: 'Piriformis', primary: 'hip_external_rotator' },
  // Rectus femoris also flexes the hip; it stays with the other quadriceps.
  rect_fem: { name: 'Rectus femoris', primary: 'knee_extensor' },
  vas_med: { name: 'Vastus medialis', primary: 'knee_extensor' },
  vas_int: { name: 'Vastus intermedius', primary: 'knee_extensor' },
  vas_lat: { name: 'Vastus lateralis', primary: 'knee_extensor' },
  // Gastrocnemius also flexes the knee; it stays with the soleus (triceps surae).
  med_gas: { name: 'Gastrocnemius medial head', primary: 'ankle_plantarflexor' },
  lat_gas: { name: 'Gastrocnemius lateral head', primary: 'ankle_plantarflexor' },
  soleus: { name: 'Soleus', primary: 'ankle_plantarflexor' },
  // Tibialis posterior is the foot's main invertor; its plantarflexion moment arm is small.
  tib_post: { name: 'Tibialis posterior', primary: 'ankle_invertor' },
  // The long toe flexors act on the ankle mainly as plantarflexors (the model has no toe-flexor group).
  flex_dig: { name: 'Flexor digitorum longus', primary: 'ankle_plantarflexor' },
  flex_hal: { name: 'Flexor hallucis longus', primary: 'ankle_plantarflexor' },
  tib_ant: { name: 'Tibialis anterior', primary: 'ankle_dorsiflexor' },
  // Peroneus brevis and longus form the lateral compartment: evertors first, weak plantarflexors.
  per_brev: { name: 'Peroneus brevis', primary: 'ankle_evertor' },
  per_long: { name: 'Peroneus longus', primary: 'ankle_evertor' },
  // Peroneus tertius lies in the anterior compartment with the toe extensors: a dorsiflexor that also everts.
  per_tert: { name: 'Peroneus tertius', primary: 'ankle_dorsiflexor' },
  ext_dig: { name: 'Extensor digitorum longus', primary: 'ankle_dorsiflexor' },
  ext_hal: { name: 'Extensor hallucis longus', primary: 'ankle_dorsiflexor' },
  ercspn: { name: 'Erector spinae', primary: 'back_extensor' },
  // The obliques are the model's only trunk flexors (it has no rectus abdominis); they also bend and rotate.
  intobl: { name: 'Internal oblique', primary: 'back_flexor' },
  extobl: { name: 'External oblique', primary: 'back_flexor' },
};

/** gait2392 ObjectGroup names (without their R_/L_ prefix) -> MuscleGroup. */
const OBJECT_GROUPS: Record<string, MuscleGroup> = {
  hip_flex: 'hip_flexor',
  hip_ext: 'hip_extensor',
  hip_abd: 'hip_abductor',
  hip_add: 'hip_adductor',
  hip_inrot: 'hip_internal_rotator',
  hip_exrot: 'hip_external_rotator',
  knee_bend: 'knee_flexor',
  knee_ext: 'knee_extensor',
  ankle_pf: 'ankle_plantarflexor',
  ankle_df: 'ankle_dorsiflexor',
  inverter: 'ankle_invertor',
  everter: 'ankle_evertor',
  back_ext: 'back_extensor',
  back_flex: 'back_flexor',
  back_rlb: 'back_lateral_bender',
  back_llb: 'back_lateral_bender',
  back_introt: 'back_rotator',
  back_extrot: 'back_rotator',
};

/** The group an ObjectGroup name stands for ("R_hip_flex" -> "hip_flexor"), or undefined if unknown. */
export function groupOfObjectGroup(objectGroup: string): MuscleGroup | undefined {
  return OBJECT_GROUPS[objectGroup.replace(/^[RL]_/, '')];
}

/** "sar_r" -> { base: "sar", side: "r" }. */
export function splitName(muscle: string): { base: string; side: Side } {
  const m = /^(.+)_([rl])$/.exec(muscle);
  if (!m) throw new OsimError(`muscle ${muscle}: name does not end in _r or _l`);
  return { base: m[1]!, side: m[2] as Side };
}

function baseInfo(muscle: string): BaseInfo & { side: Side } {
  const { base, side } = splitName(muscle);
  const info = BASES[base];
  if (!info) throw new OsimError(`muscle ${muscle}: no readable name for base "${base}" in labels.ts`);
  return { ...info, side };
}

/** "sar_r" -> "Sartorius (R)". */
export function labelOf(muscle: string): string {
  const { name, side } = baseInfo(muscle);
  return `${name} (${side.toUpperCase()})`;
}

/** The primary group first, then the model's other groups in file order, without repeats. */
export function groupsOf(muscle: string, modelGroups: readonly MuscleGroup[]): MuscleGroup[] {
  const { primary } = baseInfo(muscle);
  return [...new Set([primary, ...modelGroups])];
}

/**
 * A muscle's label, side and groups: gait2392's readable ones for its names ("sar_r" -> "Sartorius (R)"); for
 * any other name the name itself, the side its _r/_l suffix gives (none without one) and the model's groups.
 */
export function describeMuscle(
  muscle: string,
  modelGroups: readonly MuscleGroup[],
): { label: string; side?: Side; groups: MuscleGroup[] } {
  const m = /^(.+)_([rl])$/.exec(muscle);
  if (m && Object.hasOwn(BASES, m[1]!)) {
    return { label: labelOf(muscle), side: m[2] as Side, groups: groupsOf(muscle, modelGroups) };
  }
  const side = m ? { side: m[2] as Side } : {};
  return { label: muscle, ...side, groups: [...new Set(modelGroups)] };
}
