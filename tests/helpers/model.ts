// The repository's model files, validated once and shared by every test that needs them: public/muscles.json (the
// Thelen gait2392 the app loads) and public/muscles-millard.json (OpenSim's own Millard gait2392).
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { parseAnyModel, parseModel } from '../../src/model/load.ts';
import type { AnyModel, Model } from '../../src/model/schema.ts';

const MODEL_FILE = fileURLToPath(new URL('../../public/muscles.json', import.meta.url));
const MILLARD_FILE = fileURLToPath(new URL('../../public/muscles-millard.json', import.meta.url));

let cached: Model | undefined;
let cachedMillard: AnyModel | undefined;

/** public/muscles.json through parseModel (throws ModelError if it is invalid); the same object on every call. */
export function loadRepoModel(): Model {
  cached ??= parseModel(JSON.parse(readFileSync(MODEL_FILE, 'utf8')));
  return cached;
}

/** public/muscles-millard.json through parseAnyModel; the same object on every call. */
export function loadRepoMillardModel(): AnyModel {
  cachedMillard ??= parseAnyModel(JSON.parse(readFileSync(MILLARD_FILE, 'utf8')));
  return cachedMillard;
}

const fixtureModels = new Map<string, AnyModel>();

/** A model of tests/fixtures/opensim/models/ (converted by npm run model:import) through parseAnyModel; cached. */
export function loadFixtureModel(name: string): AnyModel {
  let m = fixtureModels.get(name);
  if (!m) {
    const file = fileURLToPath(new URL(`../fixtures/opensim/models/${name}.json`, import.meta.url));
    m = parseAnyModel(JSON.parse(readFileSync(file, 'utf8')));
    fixtureModels.set(name, m);
  }
  return m;
}

/**
 * An .osim text with these Thelen2003Muscles made Millard2012EquilibriumMuscles (the Thelen-only properties
 * dropped, the reader's defaults fill the rest): a model that mixes muscle classes.
 */
export function withMillardMuscles(text: string, muscles: readonly string[]): string {
  let out = text;
  for (const m of muscles) {
    out = out.replace(
      new RegExp(`<Thelen2003Muscle name="${m}">([\\s\\S]*?)</Thelen2003Muscle>`),
      (_, body: string) =>
        `<Millard2012EquilibriumMuscle name="${m}">${body.replace(/<(activation_time_constant|deactivation_time_constant|FmaxTendonStrain|FmaxMuscleStrain|KshapeActive|KshapePassive|Af|Flen|fv_linear_extrap_threshold|maximum_pennation_angle|activation1|activation2)>[^<]*<\/\1>/g, '')}</Millard2012EquilibriumMuscle>`,
    );
  }
  return out;
}
