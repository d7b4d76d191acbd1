// What scripts/reference/forces.py wrote and read: tests/fixtures/opensim/forces.json (OpenSim's states and
// forward runs) and the models of tests/fixtures/opensim/forces/ as it ran them forward: bouncing_block_30000
// without its PointOnLineConstraints (as forces.py ran it: its reference is of the free block) and its HuntCrossleyForce (a 1e8 stiffness beyond
// the fixed steps); the other files have neither.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { parseOsim } from '../../src/model/osim/parse.ts';
import type { AnyModel } from '../../src/model/schema.ts';
import type { ForwardRun } from './opensimForward.ts';
import type { RecordedState } from './opensimStates.ts';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));

/** forces.json: per model file, OpenSim's states (the springs' and bushings' records) and its forward run. */
export function readForcesFixture(): {
  states: Record<string, RecordedState[]>;
  forward: Record<string, ForwardRun>;
} {
  return JSON.parse(readFileSync(here('../fixtures/opensim/forces.json'), 'utf8'));
}

export function readForcesModel(file: string): AnyModel {
  const xml = readFileSync(here(`../fixtures/opensim/forces/${file}`), 'utf8');
  return parseOsim(
    xml
      .replace(/<PointOnLineConstraint[\s\S]*?<\/PointOnLineConstraint>/g, '')
      .replace(/<HuntCrossleyForce[\s\S]*?<\/HuntCrossleyForce>/g, ''),
    file,
  );
}
