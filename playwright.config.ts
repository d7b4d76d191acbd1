// Playwright runs the built app (vite build, then vite preview, both owned by Playwright's webServer so nothing
// is left running) in Debian's chromium; WebGL2 renders through SwiftShader.

import { createServer } from 'node:net';
import { defineConfig } from '@playwright/test';
import { chromiumLaunchOptions } from './e2e/chromium.ts';

/** A port nothing listens on now, so two suites (or a preview left open) never collide. */
function freePort(): Promise<number> {
  return new Promise((resolve, reject) => {
    const server = createServer();
    server.once('error', reject);
    server.listen(0, '127.0.0.1', () => {
      const address = server.address();
      const port = typeof address === 'object' && address ? address.port : 0;
      server.close(() => resolve(port));
    });
  });
}

// Chosen once by the runner; its worker processes inherit the environment and load this file with the same port.
process.env.E2E_PORT ||= String(await freePort());
const PORT = Number(process.env.E2E_PORT);

export default defineConfig({
  testDir: 'e2e',
  outputDir: 'test-results/e2e',
  // Two cores: one test at a time keeps the simulation's wall-clock rate honest.
  workers: 1,
  fullyParallel: false,
  timeout: 60_000,
  expect: { timeout: 15_000 },
  retries: 0,
  reporter: [['list']],
  use: {
    baseURL: `http://127.0.0.1:${PORT}/`,
    viewport: { width: 1280, height: 800 },
    // One screenshot per test, kept as an artifact under test-results/e2e/<test>/.
    screenshot: 'on',
    launchOptions: chromiumLaunchOptions,
  },
  webServer: {
    // --bypass-lock: Vite 8 refuses a second preview of the same project otherwise.
    command: `npm run build && npx vite preview --port ${PORT} --bypass-lock`,
    url: `http://127.0.0.1:${PORT}/`,
    reuseExistingServer: false,
    timeout: 120_000,
    stdout: 'ignore',
    stderr: 'pipe',
  },
});
