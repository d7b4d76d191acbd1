import { describe, expect, it } from 'vitest';
import { qualityFor, SOFTWARE_PIXEL_RATIO } from '../../../src/ui/scene/quality.ts';

describe('rendering quality', () => {
  it('treats SwiftShader and llvmpipe as software rasterisers', () => {
    for (const name of [
      'ANGLE (Google, Vulkan 1.3.0 (SwiftShader Device (Subzero) (0x0000C0DE)), SwiftShader driver)',
      'llvmpipe (LLVM 15.0.6, 256 bits)',
    ]) {
      const q = qualityFor(name, 2);
      expect(q.software).toBe(true);
      expect(q.antialias).toBe(false);
      expect(q.colourManaged).toBe(false);
      expect(q.pixelRatio).toBe(SOFTWARE_PIXEL_RATIO);
    }
  });

  it('gives a GPU antialiasing, colour management and the display pixel ratio (at most 2)', () => {
    const q = qualityFor('ANGLE (NVIDIA, NVIDIA GeForce RTX 3060 Direct3D11 vs_5_0 ps_5_0)', 3);
    expect(q).toMatchObject({ software: false, antialias: true, colourManaged: true, pixelRatio: 2 });
    expect(qualityFor('', 1).pixelRatio).toBe(1);
  });
});
