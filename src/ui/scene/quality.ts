// Rendering quality by what draws the pixels: a GPU gets antialiasing, physically based shading, colour
// management and the display's pixel ratio; a software rasteriser (SwiftShader, llvmpipe: headless Chromium,
// machines without a GPU) is bound by the pixels it fills: no multisampling, Lambert shading per vertex (vertexLit.ts) and no per-pixel
// sRGB encoding. Its drawing buffer stays at one pixel per CSS pixel: with the cheap scene, 0.75 measured no
// faster in scripts/bench-app.ts (42.7 fps against 45.0, load average 4-5), most of a frame's cost being the
// browser's compositing of the page, which does not shrink with the canvas's resolution.

export interface Quality {
  readonly software: boolean;
  readonly antialias: boolean;
  /** Drawing-buffer pixels per CSS pixel. */
  readonly pixelRatio: number;
  /**
   * Colour management: shading in linear light with the sRGB encoding applied to every pixel drawn. Without it
   * colours go to the screen as given (display values) and light is added on those: the encoding's pow() made
   * a pixel about 3.5 times as dear as a flat colour in SwiftShader.
   */
  readonly colourManaged: boolean;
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

/** Drawing-buffer pixels per CSS pixel for software rendering (see above). */
export const SOFTWARE_PIXEL_RATIO = 1;

export function qualityFor(renderer: string, devicePixelRatio: number): Quality {
  const software = SOFTWARE.test(renderer);
  return software
    ? {
        software,
        antialias: false,
        pixelRatio: SOFTWARE_PIXEL_RATIO,
        colourManaged: false,
      }
    : {
        software,
        antialias: true,
        pixelRatio: Math.min(devicePixelRatio, 2),
        colourManaged: true,
      };
}
