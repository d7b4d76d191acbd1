// The layers of src/ as the data flows: model (pure: schema, OpenSim reader, kinematics, paths, muscles, the
// ragdoll's spec) <- sim (Rapier world, fixed-step Simulation) <- control (controllers, over the Plant they own)
// <- host (worker host, protocol, CLI: composes the layers) <- ui (three.js, lil-gui, plots; talks to the
// worker through host/protocol.ts only). Each folder imports only the folders below it, so the folder graph
// has no cycle; engine and display libraries stay in their layers.
import { readdirSync, readFileSync, statSync } from 'node:fs';
import { dirname, join, normalize, relative } from 'node:path';
import { describe, expect, it } from 'vitest';

const ROOT = join(import.meta.dirname, '..', '..');
const SRC = join(ROOT, 'src');
/** Bottom to top. */
const LAYERS = ['model', 'sim', 'control', 'host', 'ui'] as const;
type Layer = (typeof LAYERS)[number];

/** Packages each layer may import (bare specifiers, by prefix); 'node:' only where Node runs the code. */
const PACKAGES: Record<Layer, readonly string[]> = {
  model: ['fast-xml-parser', 'valibot'],
  sim: ['@dimforge/rapier3d-compat'],
  control: [],
  host: ['node:'],
  ui: ['three', 'lil-gui', 'uplot'],
};

interface Import {
  readonly file: string;
  readonly specifier: string;
  readonly line: number;
}

function sourceFiles(dir: string): string[] {
  return readdirSync(dir)
    .sort()
    .flatMap((name) => {
      const path = join(dir, name);
      if (statSync(path).isDirectory()) return sourceFiles(path);
      return /\.(ts|js|mjs)$/.test(name) ? [path] : [];
    });
}

/** Static imports and re-exports, dynamic import() and `new URL('...', import.meta.url)` (the worker's entry). */
function importsOf(file: string): Import[] {
  const text = readFileSync(file, 'utf8');
  const out: Import[] = [];
  const pattern = /(?:\bfrom\s*|\bimport\s*\(\s*|\bimport\s+|new URL\(\s*)(['"])([^'"]+)\1/g;
  for (const m of text.matchAll(pattern)) {
    const line = text.slice(0, m.index).split('\n').length;
    out.push({ file: relative(ROOT, file), specifier: m[2]!, line });
  }
  // Data and style sheets (the model file, lil-gui's CSS) are not code: no layer owns them.
  return out.filter((i) => !/\.(json|css)$/.test(i.specifier));
}

function layerOf(path: string): Layer | null {
  const top = relative(SRC, path).split(/[\\/]/)[0];
  return (LAYERS as readonly string[]).includes(top ?? '') ? (top as Layer) : null;
}

const FILES = sourceFiles(SRC);
const IMPORTS = FILES.flatMap(importsOf);

/** Folder -> folders it imports, from the relative imports of src/. */
function folderGraph(): Map<Layer, Set<Layer>> {
  const graph = new Map<Layer, Set<Layer>>();
  for (const i of IMPORTS) {
    if (!i.specifier.startsWith('.')) continue;
    const from = layerOf(join(ROOT, i.file));
    const to = layerOf(normalize(join(dirname(join(ROOT, i.file)), i.specifier)));
    if (from === null || to === null || from === to) continue;
    if (!graph.has(from)) graph.set(from, new Set());
    graph.get(from)!.add(to);
  }
  return graph;
}

describe('layers of src/', () => {
  it('every top folder of src/ is a known layer', () => {
    const tops = readdirSync(SRC).filter((n) => statSync(join(SRC, n)).isDirectory());
    expect(tops.sort()).toEqual([...LAYERS].sort());
  });

  it('each folder imports only the folders below it (so the folder graph has no cycle)', () => {
    const wrong = IMPORTS.flatMap((i) => {
      if (!i.specifier.startsWith('.')) return [];
      const from = layerOf(join(ROOT, i.file))!;
      const to = layerOf(normalize(join(dirname(join(ROOT, i.file)), i.specifier)));
      if (to === null) return [`${i.file}:${i.line} imports ${i.specifier}, outside src/`];
      return LAYERS.indexOf(to) > LAYERS.indexOf(from) ? [`${i.file}:${i.line} (${from}) imports ${to}`] : [];
    });
    expect(wrong).toEqual([]);
    // The graph itself, bottom layers first: what the closing notes show.
    const graph = folderGraph();
    for (const [from, to] of graph)
      for (const t of to) expect(LAYERS.indexOf(t)).toBeLessThan(LAYERS.indexOf(from));
  });

  it('each layer imports only its own packages: no engine or DOM library in model, three / lil-gui / uplot in ui only, no Rapier in ui', () => {
    const wrong = IMPORTS.flatMap((i) => {
      if (i.specifier.startsWith('.')) return [];
      const layer = layerOf(join(ROOT, i.file))!;
      return PACKAGES[layer].some(
        (p) => i.specifier === p || i.specifier.startsWith(p.endsWith(':') ? p : `${p}/`),
      )
        ? []
        : [`${i.file}:${i.line} (${layer}) imports ${i.specifier}`];
    });
    expect(wrong).toEqual([]);
  });

  it('ui reaches the host only through its protocol (and the worker entry it starts)', () => {
    const wrong = IMPORTS.flatMap((i) => {
      if (layerOf(join(ROOT, i.file)) !== 'ui' || !i.specifier.startsWith('.')) return [];
      const target = relative(SRC, normalize(join(dirname(join(ROOT, i.file)), i.specifier)));
      if (!target.startsWith('host')) return [];
      return ['host/protocol.ts', 'host/worker.ts'].includes(target.replace(/\\/g, '/'))
        ? []
        : [`${i.file}:${i.line} imports ${target}`];
    });
    expect(wrong).toEqual([]);
  });

  it('model, sim and control touch no DOM (they run in Node and in the worker)', () => {
    const wrong = FILES.flatMap((file) => {
      const layer = layerOf(file);
      if (layer !== 'model' && layer !== 'sim' && layer !== 'control') return [];
      return readFileSync(file, 'utf8')
        .split('\n')
        .flatMap((text, k) =>
          /\b(document|window|navigator|localStorage|HTMLElement)\b/.test(text.replace(/\/\/.*$/, ''))
            ? [`${relative(ROOT, file)}:${k + 1}: ${text.trim()}`]
            : [],
        );
    });
    expect(wrong).toEqual([]);
  });

  it('finds the imports it checks (a parser that saw none would pass everything)', () => {
    expect(IMPORTS.length).toBeGreaterThan(300);
    const graph = folderGraph();
    expect([...(graph.get('ui') ?? [])].sort()).toEqual(['host', 'model']);
    expect([...(graph.get('sim') ?? [])]).toEqual(['model']);
    expect(graph.has('model')).toBe(false);
  });
});
