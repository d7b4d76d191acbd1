import { defineConfig } from 'vite';

// Cross-origin isolation (both servers): SharedArrayBuffer is available and performance.now() is not coarsened.
// The frames themselves travel as transferable buffers (src/host/protocol.ts).
const isolation = {
  'Cross-Origin-Opener-Policy': 'same-origin',
  'Cross-Origin-Embedder-Policy': 'require-corp',
};

export default defineConfig({
  server: { host: '127.0.0.1', port: 5173, strictPort: true, headers: isolation },
  preview: { host: '127.0.0.1', port: 4173, strictPort: true, headers: isolation },
  optimizeDeps: { include: ['@dimforge/rapier3d-compat'] },
  worker: { format: 'es' },
  build: { target: 'es2022', chunkSizeWarningLimit: 5000 },
});
