// The CLI as a function, so tests can run it in-process: JSON result to `out`; a one-line reason to `err` on
// bad input, and before the result one `warning:` line per input taken other than as given.
import { commands } from './commands.ts';
import { CliError } from './io.ts';

/** Warning lines printed per command; the rest are counted in one last line (a 1e5-state input could clamp all). */
export const MAX_WARNINGS = 20;

export interface Streams {
  out: (text: string) => void;
  err: (text: string) => void;
}

/** Runs one command; resolves to the exit status (0 ok, 2 bad input, 1 failure). */
export async function runCli(argv: readonly string[], streams: Streams): Promise<number> {
  const [name, ...rest] = argv;
  const names = Object.keys(commands).join('|');
  try {
    if (name === undefined || name === '--help' || name === '-h') {
      streams.err(`usage: npm run -s sim -- <${names}> [flags]\n`);
      return name === undefined ? 2 : 0;
    }
    const load = commands[name];
    if (!load) throw new CliError(`unknown command '${name}' (expected ${names})`);
    let warnings = 0;
    const warn = (line: string) => {
      warnings++;
      if (warnings <= MAX_WARNINGS) streams.err(`warning: ${line}\n`);
    };
    const result = await (await load()).run(rest, warn);
    if (warnings > MAX_WARNINGS)
      streams.err(`warning: ... and ${warnings - MAX_WARNINGS} more (${warnings} in all)\n`);
    // A command that returns text (bench) prints it as is; everything else prints as JSON.
    streams.out(typeof result === 'string' ? result : `${JSON.stringify(result)}\n`);
    return 0;
  } catch (error) {
    const message = error instanceof Error ? error.message : String(error);
    streams.err(`error: ${message.split('\n')[0]}\n`);
    return error instanceof CliError ? 2 : 1;
  }
}
