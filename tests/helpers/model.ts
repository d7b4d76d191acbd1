// The repository's public/muscles.json, validated once and shared by every test that needs the real model.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { parseModel } from '../../src/model/load.ts';
import type { Model } from '../../src/model/schema.ts';

const MODEL_FILE = fileURLToPath(new URL('../../public/muscles.json', import.meta.url));

let cached: Model | undefined;

/** public/muscles.json through parseModel (throws ModelError if it is invalid); the same object on every call. */
export function loadRepoModel(): Model {
  cached ??= parseModel(JSON.parse(readFileSync(MODEL_FILE, 'utf8')));
  return cached;
}
