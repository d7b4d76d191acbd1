// Rendering quality by what draws the pixels: a GPU gets antialiasing and soft shadows; a software
// rasteriser (SwiftShader, llvmpipe: headless Chromium, machines without a GPU) gets no multisampling,
// hard-edged shadows from a small map and Lambert shading, which keeps it near the frame rate.

export interface Quality {
  readonly software: boolean;
  readonly antialias: boolean;
  readonly shadowMapSize: number;
  readonly softShadows: boolean;
  /** Side of the shadow-receiving floor patch, m (every shadowed pixel costs shadow-map lookups). */
  readonly shadowFloor: number;
}

const SOFTWARE = /swiftshader|llvmpipe|softpipe|software/i;

/** The unmasked renderer string of a throwaway WebGL2 context ('' if there is none or it is hidden). */
export function rendererName(doc: Document): string {
  const canvas = doc.createElement('canvas');
  const gl = canvas.getContext('webgl2');
  if (!gl) return '';
  const info = gl.getExtension('WEBGL_debug_renderer_info');
  const name = info
    ? String(gl.getParameter(info.UNMASKED_RENDERER_WEBGL))
    : String(gl.getParameter(gl.RENDERER));
  gl.getExtension('WEBGL_lose_context')?.loseContext();
  return name;
}

export function qualityFor(renderer: string): Quality {
  const software = SOFTWARE.test(renderer);
  return software
    ? { software, antialias: false, shadowMapSize: 512, softShadows: false, shadowFloor: 1.6 }
    : { software, antialias: true, shadowMapSize: 1024, softShadows: true, shadowFloor: 6 };
}
