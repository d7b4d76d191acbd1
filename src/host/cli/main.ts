// `npm run -s sim -- <command> [flags]`: JSON on stdout only, logs on stderr, a one-line reason on bad input.
import { runCli } from './cli.ts';

process.exitCode = await runCli(process.argv.slice(2), {
  out: (text) => process.stdout.write(text),
  err: (text) => process.stderr.write(text),
});
