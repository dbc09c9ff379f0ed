import { defineConfig } from 'vite';

// The page is served by `tauex serve` from web/dist at /; in development `npm run dev` proxies
// the API to a running server (TAUEX_URL, default http://127.0.0.1:8080).
const target = process.env.TAUEX_URL || 'http://127.0.0.1:8080';

export default defineConfig({
  base: './',
  build: { outDir: 'dist', emptyOutDir: true, chunkSizeWarningLimit: 1000 },
  server: { proxy: { '/api': { target, ws: true } } },
});
