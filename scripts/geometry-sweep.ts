// The project's muscle path geometry against OpenSim 4.6's on any models (scripts/reference/geometry_sweep.py
// writes the reference): per model, the worst MTU length and moment arm differences over its poses, and the
// muscle, coordinate and pose where they are (a muscle OpenSim has and the project lacks: an infinite error); a model the reader refuses, with its message. Prints, never
// asserts (the distribution's models are not shipped; the tests' fixtures hold a few of them).
// Run: npx tsx scripts/geometry-sweep.ts REFERENCE.json MODELS-DIR
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { parseOsim } from '../src/model/osim/parse.ts';
import { geometryReport } from '../src/model/path/report.ts';

interface Reference {
  opensim_version: string;
  models: Record<
    string,
    {
      error?: string;
      poses?: {
        coordinates: Record<string, number>;
        muscles: Record<string, { length: number; moment_arms: Record<string, number> }>;
      }[];
    }
  >;
}

const print = (line: string) => process.stdout.write(`${line}\n`);
const [referenceFile, directory] = process.argv.slice(2);
if (referenceFile === undefined || directory === undefined) {
  process.stderr.write('usage: npx tsx scripts/geometry-sweep.ts REFERENCE.json MODELS-DIR\n');
  process.exit(2);
}
const reference = JSON.parse(readFileSync(referenceFile, 'utf8')) as Reference;
let compared = 0;
let worstLength = 0;
let worstArm = 0;
print(`OpenSim ${reference.opensim_version}: model | worst length (mm) | worst moment arm (mm)`);
for (const [name, entry] of Object.entries(reference.models)) {
  if (entry.error !== undefined || entry.poses === undefined) {
    print(`${name} | OpenSim refuses it: ${entry.error}`);
    continue;
  }
  let report: ReturnType<typeof geometryReport>;
  let loops = false;
  try {
    const model = parseOsim(readFileSync(join(directory, name), 'utf8'), name);
    const dependent = new Set((model.constraints ?? []).map((c) => c.dependent));
    const poses = entry.poses.map((p) =>
      Object.fromEntries(Object.entries(p.coordinates).filter(([c]) => !dependent.has(c))),
    );
    report = geometryReport(model, poses);
    loops = (model.bodyConstraints?.length ?? 0) > 0;
  } catch (e) {
    print(`${name} | refused: ${(e as Error).message}`);
    continue;
  }
  let muscles = 0;
  let heldStill = 0;
  let dl = 0;
  let dr = 0;
  let whereLength = '';
  let whereArm = '';
  entry.poses.forEach((pose, i) => {
    for (const [muscle, ref] of Object.entries(pose.muscles)) {
      if (i === 0) muscles++;
      const ours = report[i]!.muscles[muscle];
      if (ours === undefined) {
        dl = Number.POSITIVE_INFINITY;
        whereLength = `${muscle} missing`;
        continue;
      }
      const d = Math.abs(ours.length - ref.length);
      if (d > dl) [dl, whereLength] = [d, `${muscle}, pose ${i}`];
      for (const c of new Set([...Object.keys(ref.moment_arms), ...Object.keys(ours.moment_arms)])) {
        // A coordinate a body constraint holds still gets no moment arm here (OpenSim's is round-off over round-off).
        if (loops && !(c in ours.moment_arms)) {
          heldStill++;
          continue;
        }
        const e = Math.abs((ours.moment_arms[c] ?? 0) - (ref.moment_arms[c] ?? 0));
        if (e > dr) [dr, whereArm] = [e, `${muscle} about ${c}, pose ${i}`];
      }
    }
  });
  compared++;
  worstLength = Math.max(worstLength, dl);
  worstArm = Math.max(worstArm, dr);
  const mm = (x: number) => (x * 1000).toExponential(1);
  const still = heldStill > 0 ? ` | ${heldStill} moment arms about coordinates held still left out` : '';
  print(`${name} (${muscles} muscles) | ${mm(dl)} (${whereLength}) | ${mm(dr)} (${whereArm})${still}`);
}
print(
  `${compared} models compared: worst length ${(worstLength * 1000).toExponential(1)} mm, worst moment arm ${(worstArm * 1000).toExponential(1)} mm`,
);
