// Excitation patterns for the panel. Values are the OpenSim reference runs' where one exists
// (scripts/reference/forward.py, tests/fixtures/opensim/forward.json), so the app can be compared with it.

export interface ExcitationPattern {
  readonly id: string;
  readonly label: string;
  /** What the pattern does and, where it matters, what it does not. */
  readonly note: string;
  readonly excitations: Readonly<Record<string, number>>;
}

export const EXCITATION_PATTERNS: readonly ExcitationPattern[] = [
  {
    id: 'knee-flexion',
    label: 'Knee flexion',
    note: 'Right hamstrings with sartorius and gracilis: the right knee bends.',
    excitations: {
      semimem_r: 0.3,
      semiten_r: 0.3,
      bifemlh_r: 0.3,
      bifemsh_r: 0.3,
      sar_r: 0.5,
      grac_r: 0.5,
    },
  },
  {
    id: 'seed-experiment',
    label: 'Seed experiment',
    note:
      'The seed report (Fig. 6) flexes the knee with sartorius, gracilis and vastus intermedius. Vastus ' +
      'intermedius is a knee extensor: in OpenSim (gait2392, 0.3 each) the knee does not flex, it extends, ' +
      'and here it stays straight.',
    excitations: { sar_r: 0.3, grac_r: 0.3, vas_int_r: 0.3 },
  },
  {
    id: 'hip-flexion',
    label: 'Hip flexion',
    note: 'Right iliacus and psoas: the thigh swings forward (the hanging shank lags, so the knee bends too).',
    excitations: { iliacus_r: 0.5, psoas_r: 0.5 },
  },
  {
    id: 'plantarflexion',
    label: 'Plantarflexion',
    note: 'Right soleus and gastrocnemii: the foot points down (a hanging foot already rests plantarflexed).',
    excitations: { soleus_r: 0.5, med_gas_r: 0.3, lat_gas_r: 0.3 },
  },
  {
    id: 'dorsiflexion',
    label: 'Dorsiflexion',
    note: 'Right tibialis anterior and the long toe extensors: the foot lifts.',
    excitations: { tib_ant_r: 0.5, ext_dig_r: 0.3, ext_hal_r: 0.3 },
  },
  {
    id: 'hip-abduction',
    label: 'Hip abduction',
    note: 'Right gluteus medius and minimus: the thigh swings out to the side.',
    excitations: {
      glut_med1_r: 0.5,
      glut_med2_r: 0.5,
      glut_med3_r: 0.5,
      glut_min1_r: 0.5,
      glut_min2_r: 0.5,
      glut_min3_r: 0.5,
    },
  },
];
