// Microseconds per wrapped-path update (WrappedPath.compute + forces) for each path of the OpenSim wrap fixture
// (tests/fixtures/opensim/wrap.json): the small models' single wraps by kind, arm26's six muscles, Rajagopal's wrapped right-leg muscles and the shoulder model's, cycling
// through the fixture's poses: wall-clock and this process's CPU time (the CPU figure holds up better on a loaded
// machine). Prints, never asserts. Usage: npx tsx scripts/bench-wrap.ts [--rounds N]
import { loadavg } from 'node:os';
import { FixturePath, loadWrapFixture } from '../tests/opensim/wrapFixture.ts';

const rounds = Number(process.argv[process.argv.indexOf('--rounds') + 1]) || 5;
const fixture = loadWrapFixture();
const paths = [
  ...fixture.cases.map((c) => new FixturePath(c, 'path')),
  ...Object.keys(fixture.arm26.paths).map((m) => new FixturePath(fixture.arm26, m)),
  ...Object.keys(fixture.rajagopal.paths).map((m) => new FixturePath(fixture.rajagopal, m)),
  ...Object.keys(fixture.shoulder.paths).map((m) => new FixturePath(fixture.shoulder, m)),
];

/** Microseconds per update, wall-clock and CPU. */
function time(fp: FixturePath, repeats: number): { wall: number; cpu: number } {
  const samples = fp.fixture.samples;
  const c0 = process.cpuUsage();
  const t0 = performance.now();
  for (let r = 0; r < repeats; r++)
    for (const s of samples) {
      fp.compute(s);
      fp.path.forces();
    }
  const n = repeats * samples.length;
  const c = process.cpuUsage(c0);
  return { wall: ((performance.now() - t0) * 1000) / n, cpu: (c.user + c.system) / n };
}

for (const fp of paths) time(fp, 20); // warm-up
process.stdout.write(
  `load average ${loadavg()
    .map((x) => x.toFixed(2))
    .join(' ')}\n`,
);
for (const fp of paths) {
  const us: number[] = [];
  const cpu: number[] = [];
  for (let r = 0; r < rounds; r++) {
    const t = time(fp, 10);
    us.push(t.wall);
    cpu.push(t.cpu);
  }
  us.sort((a, b) => a - b);
  cpu.sort((a, b) => a - b);
  const label = ['arm26', 'rajagopal', 'shoulder'].includes(fp.fixture.name)
    ? `${fp.fixture.name} ${fp.name}`
    : fp.fixture.name;
  process.stdout.write(
    `${label.padEnd(32)} min ${us[0]!.toFixed(1).padStart(8)} us  median ${us[rounds >> 1]!.toFixed(1).padStart(8)} us  cpu min ${cpu[0]!.toFixed(1).padStart(8)} us\n`,
  );
}
