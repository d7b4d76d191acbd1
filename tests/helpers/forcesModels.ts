// The models of tests/fixtures/opensim/forces/ as scripts/reference/forces.py ran them forward: bouncing_block_30000
// without its PointOnLineConstraints (which the reader refuses) and its HuntCrossleyForce (a 1e8 stiffness beyond
// the fixed steps); the other files have neither.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { parseOsim } from '../../src/model/osim/parse.ts';
import type { AnyModel } from '../../src/model/schema.ts';

export function readForcesModel(file: string): AnyModel {
  const xml = readFileSync(
    fileURLToPath(new URL(`../fixtures/opensim/forces/${file}`, import.meta.url)),
    'utf8',
  );
  return parseOsim(
    xml
      .replace(/<PointOnLineConstraint[\s\S]*?<\/PointOnLineConstraint>/g, '')
      .replace(/<HuntCrossleyForce[\s\S]*?<\/HuntCrossleyForce>/g, ''),
    file,
  );
}
