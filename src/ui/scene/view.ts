// The three.js view: Y up, an orbit camera framing the body, a key light with (planar) shadows, a ground grid, the
// bench the pelvis hangs on in the fixed mode, the bodies (the bone meshes once loaded, or the capsules: the simple
// view) and the muscle lines; the camera follows the pelvis over the ground when it moves there. Pointer picking of
// muscles in screen space. Every listener and observer it adds is removed by dispose().
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { mergeGeometries } from 'three/examples/jsm/utils/BufferGeometryUtils.js';
import {
  BODY_STRIDE,
  type FrameBuffers,
  M_POINT_COUNT,
  MUSCLE_STRIDE,
  type SimLayout,
} from '../../host/protocol.ts';
import type { BoneAsset } from '../../model/mesh/boneAsset.ts';
import type { ColourScale } from '../colour.ts';
import type { CameraState } from '../urlState.ts';
import { BalanceMarkers } from './balanceMarkers.ts';
import { BodyMeshes, capsuleGeometry } from './bodies.ts';
import { boneGeometryOf, bonesFit } from './bones.ts';
import { framing, growFraming } from './framing.ts';
import { MUSCLE_WIDTH, MuscleLines } from './muscleLines.ts';
import { nearestMuscle } from './picking.ts';
import { PlanarShadow } from './planarShadow.ts';
import { type Quality, qualityFor, rendererName } from './quality.ts';
import type { SceneLights } from './vertexLit.ts';

/** Pixels from a muscle line within which the pointer picks it. */
const PICK_DISTANCE = 8;
const BACKGROUND = 0x20242b;
const BENCH_COLOUR = 0x5b6472;
/** Sky and ground colours of the hemisphere light, its intensity; the key light's position and intensity. */
const SKY = 0xdfe8ff;
const GROUND = 0x3a3228;
const HEMISPHERE_INTENSITY = 1.2;
const KEY_POSITION = [2.5, 4, 2] as const;
const KEY_INTENSITY = 2.2;
/** Bench (m): the post's side, the seat's size, how far behind the pelvis each stands. Drawn with the bones. */
const POST_SIDE = 0.06;
const SEAT_SIZE = [0.2, 0.04, 0.3] as const;
const POST_BEHIND = 0.22;
const SEAT_BEHIND = 0.14;
/** Where the grid goes in the fixed mode: this far below the lowest point of the body at the start (m). */
const FLOOR_GAP = 0.15;
/** Frames between two checks of a loaded model's extent against its framing (growFrame; about 4 a second). */
const GROWTH_EVERY = 15;
/** The share of the framed box's size a body may reach past it before the framing grows (growFraming). */
const GROWTH_SLACK = 0.05;
/** View height (or width) / the body's when the camera frames the body. */
const FRAME_MARGIN = 1.15;
/**
 * The bone meshes' depth is pushed back by this (glPolygonOffset factor and units) so a muscle line lying on a
 * bone's surface is drawn over it rather than half inside it.
 */
const BONE_DEPTH_OFFSET = 4;
/** The camera's start: from the front right, a little above (OpenSim's x is forward, z to the right). */
const START_POSITION = [2.6, 1.3, 2.4] as const;
const START_TARGET = [0, 0.55, 0] as const;
/** Ground grid: side (m), cells a side, centre-line and line colours. */
const GRID_SIZE = 6;
const GRID_CELLS = 30;
const GRID_CENTRE = 0x8a93a3;
const GRID_LINE = 0x4a515d;

/** From the start view's target towards its camera. */
function startDirection(): THREE.Vector3 {
  return new THREE.Vector3(...START_POSITION).sub(new THREE.Vector3(...START_TARGET));
}

export interface ViewEvents {
  /** Pointer over a muscle (index) or off all of them (-1); client coordinates for the tooltip. */
  hover(muscle: number, clientX: number, clientY: number): void;
  /** A click on a muscle, or on nothing (-1). */
  pick(muscle: number): void;
  /** The user moved the camera (fires when a drag or zoom ends). */
  camera(state: CameraState): void;
  /**
   * A shift-drag on a body (the pelvis free): push it along the drag's direction on the floor (x, 0, z, a unit
   * vector in ground) with an impulse (N s) that grows with the drag's length.
   */
  push?(body: number, direction: readonly [number, number, number], impulse: number): void;
}

/** A shift-drag starts on the body whose frame origin is within this many pixels of the pointer (the nearest). */
const PUSH_PICK_DISTANCE = 60;
/** N s of push per pixel of drag, and the most one drag gives (SCONE's standing-balance push is 15 N s). */
const PUSH_PER_PIXEL = 0.1;
const MAX_PUSH = 60;

export class SceneView {
  readonly renderer: THREE.WebGLRenderer;
  readonly camera = new THREE.PerspectiveCamera(35, 1, 0.05, 100);
  private readonly scene = new THREE.Scene();
  private readonly controls: OrbitControls;
  private readonly resize: ResizeObserver;
  private readonly ground = new THREE.Group();
  private readonly grid: THREE.GridHelper;
  /** The shadows of the bones and the bench on the floor. */
  private readonly shadow: PlanarShadow;
  /** The scene's lights for per-vertex shading (software rendering), or null (three.js's materials). */
  private readonly lights: SceneLights | null;
  /** Placeholder objects that compiled the shaders before the first frame; dropped after the first draw. */
  private warm: { bodies: BodyMeshes; muscles: MuscleLines } | null = null;
  private bodies: BodyMeshes | null = null;
  /**
   * Under the bones, the capsules cast the shadow (their own mesh hidden): the bones' tens of thousands of
   * triangles drawn a second time, flattened, cost as much again in SwiftShader, for a shadow that looks the same.
   */
  private caster: BodyMeshes | null = null;
  /** The pose controller's target pose, drawn translucent (hidden while pose control is off). */
  private ghost: BodyMeshes | null = null;
  private muscles: MuscleLines | null = null;
  private colourScale: ColourScale = 'seed';
  private layout: SimLayout | null = null;
  /** Copies of the last frame's points and muscle floats: its buffers go back to the worker after drawing. */
  private points = new Float32Array(0);
  private muscleFloats = new Float32Array(0);
  private counts = new Float32Array(0);
  private screen = new Float32Array(0);
  private floorPlaced = false;
  /** The last frame's body poses (BODY_STRIDE), for picking the body a shift-drag pushes. */
  private lastBodies = new Float32Array(0);
  /** The support, COM and centre of pressure on the floor (the free pelvis only). */
  private readonly balance = new BalanceMarkers();
  private selected = -1;
  private hovered = -1;
  private framed = false;
  /**
   * A loaded model's framing (frameNextLayout) holds until the user moves the camera: the bodies drawn again (its
   * meshes arriving in place of the inertia ellipsoids) are framed again.
   */
  private autoFrame = false;
  /** The direction frameNextLayout frames from (null: the camera's own). */
  private frameFrom: THREE.Vector3 | null = null;
  /** What the camera last framed (frameBody), grown while autoFrame holds as a model's bodies swing out of it. */
  private readonly framedBox = new THREE.Box3();
  /** Frames since the drawn bodies' extent was last held against framedBox. */
  private sinceGrowth = 0;
  /** The bone meshes once loaded (drawn unless the view is simple), and whether the capsules are drawn instead. */
  private boneAsset: BoneAsset | null = null;
  private simple = false;
  /** The bench drawn with the bodies in the fixed mode (world space), kept for a rebuild of the bodies. */
  private bench: THREE.BufferGeometry | null = null;
  /**
   * Whether framing takes in the muscles' path points too (a loaded model's muscles may start on a body drawn
   * with nothing, as arm26's do on its massless base; gait2392's lie on its bodies).
   */
  private frameMuscles = false;
  /** Whether the layout's fixed pelvis sits on the bench (setLayout). */
  private benchWanted = true;
  /** The pelvis's last ground position (x, z) the camera followed (free pelvis, played motion), or null. */
  private followed: { x: number; z: number } | null = null;
  private readonly disposers: (() => void)[] = [];
  private readonly tmp = new THREE.Vector3();
  readonly quality: Quality;
  /** Something on screen changed since the last render. */
  private needsRender = true;

  constructor(
    private readonly container: HTMLElement,
    private readonly events: ViewEvents,
    initialCamera: CameraState | null,
  ) {
    this.quality = qualityFor(rendererName(container.ownerDocument), window.devicePixelRatio);
    // Before any colour is made: without colour management three.js takes colours as display values.
    THREE.ColorManagement.enabled = this.quality.colourManaged;
    // The stencil buffer keeps the planar shadow from darkening a floor pixel twice.
    this.renderer = new THREE.WebGLRenderer({ antialias: this.quality.antialias, stencil: true });
    this.renderer.outputColorSpace = this.quality.colourManaged
      ? THREE.SRGBColorSpace
      : THREE.LinearSRGBColorSpace;
    this.renderer.setPixelRatio(this.quality.pixelRatio);
    this.renderer.domElement.dataset.testid = 'scene';
    container.append(this.renderer.domElement);

    this.scene.background = new THREE.Color(BACKGROUND);
    const hemisphere = new THREE.HemisphereLight(SKY, GROUND, HEMISPHERE_INTENSITY);
    const key = new THREE.DirectionalLight(0xffffff, KEY_INTENSITY);
    key.position.set(...KEY_POSITION);
    this.scene.add(hemisphere, key, key.target);
    const toKey = key.position.clone().sub(key.target.position);
    // Software rendering lights the bones and the bench per vertex with the same lights (vertexLit.ts).
    this.lights = this.quality.software
      ? {
          sky: hemisphere.color,
          ground: hemisphere.groundColor,
          hemisphereIntensity: HEMISPHERE_INTENSITY,
          toKey,
          keyColour: key.color,
          keyIntensity: KEY_INTENSITY,
        }
      : null;
    this.shadow = new PlanarShadow(toKey);
    // One-pixel line primitives: in SwiftShader cheaper than the same lines drawn as thin triangles.
    this.grid = new THREE.GridHelper(GRID_SIZE, GRID_CELLS, GRID_CENTRE, GRID_LINE);
    // First of all (renderOrder): the shadows darken the grid lines under them too.
    this.grid.renderOrder = -2;
    this.ground.add(this.grid);
    this.scene.add(this.ground);
    this.scene.add(this.balance.root);

    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.enableDamping = false;
    if (initialCamera) {
      this.camera.position.set(...initialCamera.position);
      this.controls.target.set(...initialCamera.target);
      this.framed = true;
    } else {
      this.camera.position.set(...START_POSITION);
      this.controls.target.set(...START_TARGET);
    }
    this.controls.update();
    const onEnd = () => this.events.camera(this.cameraState());
    const onChange = () => {
      this.needsRender = true;
    };
    const onStart = () => {
      this.autoFrame = false;
    };
    this.controls.addEventListener('start', onStart);
    this.controls.addEventListener('end', onEnd);
    this.controls.addEventListener('change', onChange);
    this.disposers.push(() => {
      this.controls.removeEventListener('start', onStart);
      this.controls.removeEventListener('end', onEnd);
      this.controls.removeEventListener('change', onChange);
    });

    // On the view itself, so it is at hand on a phone with the panel closed.
    const reset = container.ownerDocument.createElement('button');
    reset.type = 'button';
    reset.textContent = 'Reset view';
    reset.title = 'Frame the whole body from the front right';
    reset.dataset.testid = 'reset-view';
    reset.className = 'view-reset';
    Object.assign(reset.style, { position: 'absolute', top: '8px', right: '8px', zIndex: '1' });
    const onReset = () => this.resetView();
    reset.addEventListener('click', onReset);
    container.append(reset);
    this.disposers.push(() => {
      reset.removeEventListener('click', onReset);
      reset.remove();
    });

    this.resize = new ResizeObserver(() => this.fit());
    this.resize.observe(container);
    this.fit();

    const canvas = this.renderer.domElement;
    let down: { x: number; y: number } | null = null;
    // Shift-drag pushes (MuJoCo's viewer perturbs a body so): taken before the orbit controls, which would pan.
    let pushing: { body: number; x: number; y: number } | null = null;
    const onPushDown = (e: PointerEvent) => {
      if (!e.shiftKey || !this.layout || this.layout.groundHeight === null || !this.events.push) return;
      const body = this.bodyAt(e.clientX, e.clientY);
      if (body < 0) return;
      pushing = { body, x: e.clientX, y: e.clientY };
      this.controls.enabled = false;
      e.stopImmediatePropagation();
      e.preventDefault();
    };
    const onPushUp = (e: PointerEvent) => {
      if (!pushing) return;
      const dx = e.clientX - pushing.x;
      const dy = e.clientY - pushing.y;
      const length = Math.hypot(dx, dy);
      if (length > 4) {
        // The drag on the screen as a direction on the floor: the camera's right and its forward, level.
        const right = new THREE.Vector3().setFromMatrixColumn(this.camera.matrixWorld, 0).setY(0).normalize();
        const forward = new THREE.Vector3()
          .setFromMatrixColumn(this.camera.matrixWorld, 2)
          .setY(0)
          .normalize();
        const d = right.multiplyScalar(dx).addScaledVector(forward, dy).normalize();
        this.events.push?.(pushing.body, [d.x, 0, d.z], Math.min(MAX_PUSH, PUSH_PER_PIXEL * length));
      }
      pushing = null;
      this.controls.enabled = true;
    };
    canvas.addEventListener('pointerdown', onPushDown, { capture: true });
    window.addEventListener('pointerup', onPushUp);
    this.disposers.push(() => {
      canvas.removeEventListener('pointerdown', onPushDown, { capture: true });
      window.removeEventListener('pointerup', onPushUp);
    });
    const onMove = (e: PointerEvent) => {
      const m = this.pickAt(e.clientX, e.clientY);
      if (m !== this.hovered) {
        this.hovered = m;
        this.highlight();
      }
      this.events.hover(m, e.clientX, e.clientY);
    };
    const onLeave = () => {
      this.hovered = -1;
      this.highlight();
      this.events.hover(-1, 0, 0);
    };
    const onDown = (e: PointerEvent) => {
      down = { x: e.clientX, y: e.clientY };
    };
    const onUp = (e: PointerEvent) => {
      // A click, not the end of an orbit drag.
      if (down && Math.hypot(e.clientX - down.x, e.clientY - down.y) < 4) {
        this.events.pick(this.pickAt(e.clientX, e.clientY));
      }
      down = null;
    };
    canvas.addEventListener('pointermove', onMove);
    canvas.addEventListener('pointerleave', onLeave);
    canvas.addEventListener('pointerdown', onDown);
    canvas.addEventListener('pointerup', onUp);
    this.disposers.push(() => {
      canvas.removeEventListener('pointermove', onMove);
      canvas.removeEventListener('pointerleave', onLeave);
      canvas.removeEventListener('pointerdown', onDown);
      canvas.removeEventListener('pointerup', onUp);
    });
  }

  /**
   * Compiles every shader the scene uses by rendering placeholder bones (and their shadow) and a
   * muscle into a single pixel: in a software rasteriser that takes a few hundred ms, spent while the worker
   * is still loading instead of before the first frame.
   */
  warmUp(): void {
    const layout: SimLayout = {
      dt: 1,
      config: { pelvis: 'fixed', preset: 'seed', activationDynamics: true, muscleModel: 'thelen' },
      bodies: [
        {
          name: 'warm-up',
          shapes: [
            { kind: 'capsule', from: [0, 0, 0], to: [0, 0.3, 0], radius: 0.05 },
            { kind: 'box', center: [0, 0, 0], halfExtents: [0.1, 0.02, 0.05] },
            { kind: 'ball', center: [0, 0, 0], radius: 0.05 },
          ],
        },
      ],
      muscles: ['warm-up'],
      pointFirst: [0],
      pointCapacity: [2],
      coordinates: [],
      groundHeight: 0,
    };
    const bodies = new BodyMeshes(layout, this.lights, this.shadow);
    const muscles = new MuscleLines(layout, this.renderer.getPixelRatio(), this.quality.colourManaged);
    muscles.setHighlights(0, -1);
    muscles.update(Float32Array.of(0, 0, 0, 0, 0.3, 0), Float32Array.of(0, 0, 0, 0, 2));
    this.scene.add(bodies.root, muscles.root);
    const r = this.renderer;
    r.setScissorTest(true);
    r.setScissor(0, 0, 1, 1);
    r.render(this.scene, this.camera);
    r.setScissorTest(false);
    bodies.root.visible = false;
    muscles.root.visible = false;
    this.warm = { bodies, muscles };
    this.needsRender = true;
  }

  cameraState(): CameraState {
    const p = this.camera.position;
    const t = this.controls.target;
    return { position: [p.x, p.y, p.z], target: [t.x, t.y, t.z] };
  }

  /**
   * A new layout to draw. `bench`: whether a fixed pelvis is drawn on its bench (gait2392's ragdoll; a loaded
   * model's root is held without one).
   */
  setLayout(
    layout: SimLayout,
    options: { readonly bench?: boolean; readonly frameMuscles?: boolean } = {},
  ): void {
    this.benchWanted = options.bench ?? true;
    this.frameMuscles = options.frameMuscles ?? false;
    // A model's framing holds for its first layout only: a restart keeps the camera where it is.
    if (this.framed) this.autoFrame = false;
    this.bodies?.dispose();
    this.muscles?.dispose();
    this.ghost?.dispose();
    this.layout = layout;
    // The bench is placed again with the new layout's first frame (its pelvis mode may differ).
    this.bench?.dispose();
    this.bench = null;
    this.followed = null;
    this.bodies = this.bodyMeshes(layout);
    this.ghost = new BodyMeshes(layout, this.lights, null, true);
    this.ghost.root.visible = false;
    this.scene.add(this.ghost.root);
    this.muscles = new MuscleLines(layout, this.renderer.getPixelRatio(), this.quality.colourManaged);
    this.muscles.scale = this.colourScale;
    this.scene.add(this.bodies.root, this.muscles.root);
    if (this.caster) this.scene.add(this.caster.root);
    const slots = layout.pointCapacity.reduce((s, c) => s + c, 0);
    this.points = new Float32Array(3 * slots);
    this.screen = new Float32Array(3 * slots);
    this.counts = new Float32Array(layout.muscles.length);
    this.muscleFloats = new Float32Array(MUSCLE_STRIDE * layout.muscles.length);
    this.floorPlaced = false;
    this.highlight();
  }

  /** The bodies as drawn: bone meshes when loaded and wanted, else the capsules. */
  private bodyMeshes(layout: SimLayout): BodyMeshes {
    const asset = this.boneAsset && !this.simple && bonesFit(this.boneAsset, layout) ? this.boneAsset : null;
    const bones = asset ? boneGeometryOf(asset, layout) : null;
    const bodies = new BodyMeshes(layout, this.lights, bones ? null : this.shadow, false, bones);
    this.caster?.dispose();
    this.caster = null;
    if (bones) {
      this.caster = new BodyMeshes(layout, this.lights, this.shadow, false, capsuleGeometry(layout, true));
      this.caster.mesh.visible = false;
      const material = bodies.mesh.material as THREE.Material;
      material.polygonOffset = true;
      material.polygonOffsetFactor = BONE_DEPTH_OFFSET;
      material.polygonOffsetUnits = BONE_DEPTH_OFFSET;
    }
    const canvas = this.renderer.domElement;
    canvas.dataset.view = bones ? 'bones' : 'simple';
    canvas.dataset.boneTriangles = String(bones ? bones.index.length / 3 : 0);
    return bodies;
  }

  /** The bone meshes to draw on the bodies (null: none, the capsules). */
  setBones(asset: BoneAsset | null): void {
    this.boneAsset = asset;
    this.rebuildBodies();
  }

  /** The simple view: the capsules even when the bones are loaded. */
  setSimple(simple: boolean): void {
    if (simple === this.simple) return;
    this.simple = simple;
    this.rebuildBodies();
  }

  /** New drawn bodies for the same layout, where the last frame put them, with the bench. */
  private rebuildBodies(): void {
    if (!this.layout || !this.bodies) return;
    this.bodies.dispose();
    this.bodies = this.bodyMeshes(this.layout);
    this.scene.add(this.bodies.root);
    if (this.caster) this.scene.add(this.caster.root);
    for (const b of [this.bodies, this.caster]) {
      if (!b) continue;
      if (this.bench) b.setFixture(this.bench, BENCH_COLOUR);
      if (this.lastBodies.length > 0) b.update(this.lastBodies);
    }
    if (this.autoFrame && this.framed && this.lastBodies.length > 0) this.frameBody(startDirection());
    this.needsRender = true;
  }

  /** The body whose frame origin is nearest the pointer on the screen, within PUSH_PICK_DISTANCE, or -1. */
  private bodyAt(clientX: number, clientY: number): number {
    const rect = this.renderer.domElement.getBoundingClientRect();
    const p = new THREE.Vector3();
    let best = -1;
    let nearest = PUSH_PICK_DISTANCE;
    for (let b = 0; b * BODY_STRIDE < this.lastBodies.length; b++) {
      const o = BODY_STRIDE * b;
      p.set(this.lastBodies[o]!, this.lastBodies[o + 1]!, this.lastBodies[o + 2]!).project(this.camera);
      const x = rect.left + ((p.x + 1) / 2) * rect.width;
      const y = rect.top + ((1 - p.y) / 2) * rect.height;
      const d = Math.hypot(x - clientX, y - clientY);
      if (d < nearest) {
        nearest = d;
        best = b;
      }
    }
    return best;
  }

  /**
   * Shows a frame; its buffers are not kept (the page hands them back to the worker after rendering).
   * `playing`: the frame is a played motion's, whose pelvis the camera follows as it does the free pelvis.
   */
  update(frame: FrameBuffers, playing = false): void {
    if (!this.bodies || !this.muscles || !this.layout) return;
    this.bodies.update(frame.bodies);
    this.caster?.update(frame.bodies);
    if (this.lastBodies.length !== frame.bodies.length)
      this.lastBodies = new Float32Array(frame.bodies.length);
    this.lastBodies.set(frame.bodies);
    this.points.set(frame.points);
    this.muscleFloats.set(frame.muscles);
    this.muscles.update(this.points, this.muscleFloats);
    const segments = String(this.muscles.segments);
    // For the benchmark and tests: the muscle segments drawn (set when it changes: no attribute write a frame).
    const canvas = this.renderer.domElement;
    if (canvas.dataset.muscleSegments !== segments) canvas.dataset.muscleSegments = segments;
    for (let m = 0; m < this.counts.length; m++)
      this.counts[m] = frame.muscles[MUSCLE_STRIDE * m + M_POINT_COUNT]!;
    if (!this.floorPlaced) {
      this.placeFloor(this.layout, frame.bodies);
      this.floorPlaced = true;
    }
    if (this.layout.groundHeight !== null) this.balance.update(frame.balance, this.shadow.floorY);
    else this.balance.hide();
    // Following starts afresh when it starts (a motion opened on the bench): no jump to where the body was.
    if (this.layout.groundHeight !== null || playing) this.follow(frame.bodies);
    else {
      this.followed = null;
      if (this.autoFrame && this.framed && ++this.sinceGrowth >= GROWTH_EVERY) {
        this.sinceGrowth = 0;
        this.growFrame();
      }
    }
    this.needsRender = true;
  }

  /**
   * A loaded model framed at its first frame may swing out of view (a pendulum released): until the user moves
   * the camera, the framing grows to take in where its bodies have been, looking from where the camera looks.
   */
  private growFrame(): void {
    if (!growFraming(this.framedBox, this.drawnBox(), GROWTH_SLACK)) return;
    this.frameBox(this.framedBox.clone(), this.camera.position.clone().sub(this.controls.target));
  }

  /**
   * The free pelvis (or a played motion's) walks off: camera and target move with its ground position (x, z), so
   * the view keeps its angle and distance and the body stays where it was on the screen; height is left alone (a
   * fall stays a fall). The target is on the canvas as data-camera-target (m, to the millimetre).
   */
  private follow(bodies: Float32Array): void {
    const x = bodies[0]!;
    const z = bodies[2]!;
    if (this.followed) {
      const dx = x - this.followed.x;
      const dz = z - this.followed.z;
      if (dx !== 0 || dz !== 0) {
        this.camera.position.x += dx;
        this.camera.position.z += dz;
        this.controls.target.x += dx;
        this.controls.target.z += dz;
        this.controls.update();
        const t = this.controls.target;
        this.renderer.domElement.dataset.cameraTarget = [t.x, t.y, t.z].map((v) => v.toFixed(3)).join(',');
      }
    }
    this.followed = { x, z };
  }

  /** The target pose's body frames (a frame's bodies layout), or null to hide the ghost. */
  setGhost(bodies: Float32Array | null): void {
    if (!this.ghost) return;
    this.ghost.root.visible = bodies !== null;
    if (bodies) this.ghost.update(bodies);
    this.needsRender = true;
  }

  /** Draws now, changed or not: a screenshot reads the canvas in the same task, before the page composites it. */
  drawNow(): void {
    this.needsRender = true;
    this.render();
  }

  /** Draws if anything changed since the last draw; true if it drew. */
  render(): boolean {
    if (!this.needsRender) return false;
    this.needsRender = false;
    // The camera drawn from, for tests: position then target (m, to the millimetre).
    const p = this.camera.position;
    const t = this.controls.target;
    this.renderer.domElement.dataset.camera = [p.x, p.y, p.z, t.x, t.y, t.z]
      .map((v) => v.toFixed(3))
      .join(',');
    this.renderer.render(this.scene, this.camera);
    if (this.warm && this.bodies) {
      // The real objects now hold the compiled programs; the placeholders can go.
      this.warm.bodies.dispose();
      this.warm.muscles.dispose();
      this.warm = null;
    }
    return true;
  }

  setSelected(muscle: number): void {
    this.selected = muscle;
    this.highlight();
  }

  /** The muscle lines' colour scale, recoloured from the last frame now (paused or not). */
  setColourScale(scale: ColourScale): void {
    this.colourScale = scale;
    if (this.muscles) this.muscles.scale = scale;
    this.highlight();
  }

  private highlight(): void {
    if (this.muscles) {
      this.muscles.setHighlights(this.selected, this.hovered);
      this.muscles.update(this.points, this.muscleFloats);
    }
    this.needsRender = true;
  }

  private fit(): void {
    const w = Math.max(1, this.container.clientWidth);
    const h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.needsRender = true;
  }

  /**
   * Floor under the feet (the worker's ground in the free mode), the bench behind the pelvis when fixed.
   * `bodies`: the frame's body transforms (the pelvis, body 0, first).
   */
  private placeFloor(layout: SimLayout, bodies: Float32Array): void {
    const box = this.bodies!.bounds();
    const floor = layout.groundHeight ?? box.min.y - FLOOR_GAP;
    this.grid.position.y = floor;
    const pelvis = new THREE.Vector3(bodies[0], bodies[1], bodies[2]);
    const height = Math.max(0.01, pelvis.y - floor);
    const post = new THREE.BoxGeometry(POST_SIDE, height, POST_SIDE).translate(
      pelvis.x - POST_BEHIND,
      floor + height / 2,
      pelvis.z,
    );
    const seat = new THREE.BoxGeometry(...SEAT_SIZE).translate(pelvis.x - SEAT_BEHIND, pelvis.y, pelvis.z);
    // The bench (post and seat) only holds the pelvis in the fixed mode; it is drawn with the bones.
    const bench = mergeGeometries([post, seat]);
    this.bench?.dispose();
    this.bench = layout.config.pelvis === 'fixed' && this.benchWanted ? bench : null;
    this.renderer.domElement.dataset.bench = this.bench ? 'shown' : 'hidden';
    this.bodies!.setFixture(this.bench, BENCH_COLOUR);
    this.caster?.setFixture(this.bench, BENCH_COLOUR);
    for (const g of [post, seat]) g.dispose();
    if (!this.bench) bench.dispose();
    this.shadow.floorY = floor;
    if (!this.framed) {
      this.frameBody(this.frameFrom ?? this.camera.position.clone().sub(this.controls.target));
      this.frameFrom = null;
      this.framed = true;
    }
  }

  /**
   * Looks at the body's bounding box centre from `direction` (towards the camera), just far enough that the
   * whole box fits the view with FRAME_MARGIN to spare in both height and width, whatever the aspect.
   */
  private frameBody(direction: THREE.Vector3): void {
    if (!this.bodies) return;
    this.frameBox(this.drawnBox(), direction);
  }

  /** The drawn bodies' bounding box, with the muscles' path points where frameMuscles says so. */
  private drawnBox(): THREE.Box3 {
    const box = this.bodies?.bounds() ?? new THREE.Box3();
    if (this.frameMuscles && this.layout) {
      const p = this.points;
      const v = this.tmp;
      this.layout.pointFirst.forEach((first, m) => {
        for (let s = first; s < first + this.counts[m]!; s++) box.expandByPoint(v.fromArray(p, 3 * s));
      });
    }
    return box;
  }

  /** frameBody's view of a given box (kept as framedBox). */
  private frameBox(box: THREE.Box3, direction: THREE.Vector3): void {
    if (box.isEmpty()) return;
    this.framedBox.copy(box);
    const back = direction.clone().normalize();
    const c = this.camera;
    const h = Math.max(1, this.container.clientHeight);
    const covered = this.coveredEdges();
    const { distance, target } = framing(
      box,
      back,
      c.up,
      c.fov,
      c.aspect,
      FRAME_MARGIN,
      c.near,
      covered.top / h,
      covered.bottom / h,
    );
    this.controls.target.copy(target);
    this.camera.position.copy(target).addScaledVector(back, distance);
    this.controls.update();
    this.needsRender = true;
  }

  /**
   * How far (CSS px) the elements over the view (its Reset view button, the motion bar) reach in from its top and
   * bottom edges: those in its top quarter cover the top, those in its bottom quarter the bottom, each at most a
   * quarter of the view, so that the framing keeps the body out from under them.
   */
  private coveredEdges(): { top: number; bottom: number } {
    const view = this.container.getBoundingClientRect();
    const quarter = view.height / 4;
    let top = 0;
    let bottom = 0;
    for (const e of this.container.children) {
      if (e === this.renderer.domElement) continue;
      const r = e.getBoundingClientRect();
      if (r.width === 0 || r.height === 0 || r.right <= view.left || r.left >= view.right) continue;
      if (r.top - view.top < quarter) top = Math.max(top, r.bottom - view.top);
      else if (view.bottom - r.bottom < quarter) bottom = Math.max(bottom, view.bottom - r.top);
    }
    return { top: Math.min(Math.max(top, 0), quarter), bottom: Math.min(Math.max(bottom, 0), quarter) };
  }

  /** The start view again: the body framed from the front right; the link takes the new camera. */
  resetView(): void {
    this.autoFrame = false;
    this.frameBody(startDirection());
    this.events.camera(this.cameraState());
  }

  /**
   * Frames the next layout's bodies from the front right at its first frame (a model opened: its bodies where
   * they start), and again when they are drawn anew (its meshes came), until the user moves the camera.
   */
  frameNextLayout(): void {
    this.framed = false;
    this.frameFrom = startDirection();
    this.autoFrame = true;
  }

  /** Puts the camera where `state` says (a view given back: the one before a model opened). */
  setCamera(state: CameraState): void {
    this.autoFrame = false;
    this.framed = true;
    this.camera.position.set(...state.position);
    this.controls.target.set(...state.target);
    this.controls.update();
    this.needsRender = true;
  }

  /** Screen positions (CSS px, relative to the canvas) and depth of every point slot of the last frame. */
  private project(): void {
    const p = this.points;
    const v = this.tmp;
    const w = this.container.clientWidth;
    const h = this.container.clientHeight;
    this.camera.updateMatrixWorld();
    for (let s = 0; 3 * s + 2 < p.length; s++) {
      v.set(p[3 * s]!, p[3 * s + 1]!, p[3 * s + 2]!).project(this.camera);
      const visible = v.z > -1 && v.z < 1;
      this.screen[3 * s] = visible ? ((v.x + 1) / 2) * w : Number.NaN;
      this.screen[3 * s + 1] = visible ? ((1 - v.y) / 2) * h : Number.NaN;
      this.screen[3 * s + 2] = v.z;
    }
  }

  private pickAt(clientX: number, clientY: number): number {
    if (!this.layout) return -1;
    this.project();
    const rect = this.renderer.domElement.getBoundingClientRect();
    return nearestMuscle(
      this.screen,
      this.layout.pointFirst,
      this.counts,
      clientX - rect.left,
      clientY - rect.top,
      PICK_DISTANCE,
      MUSCLE_WIDTH / 2,
    );
  }

  dispose(): void {
    for (const d of this.disposers) d();
    this.resize.disconnect();
    this.controls.dispose();
    this.bodies?.dispose();
    this.caster?.dispose();
    this.ghost?.dispose();
    this.muscles?.dispose();
    this.warm?.bodies.dispose();
    this.warm?.muscles.dispose();
    this.bench?.dispose();
    disposeChildren(this.ground);
    this.balance.dispose();
    this.shadow.dispose();
    this.renderer.dispose();
    this.renderer.domElement.remove();
  }
}

function disposeChildren(group: THREE.Group): void {
  for (const child of [...group.children]) {
    child.traverse((o) => {
      const mesh = o as THREE.Mesh;
      mesh.geometry?.dispose();
      const material = mesh.material as THREE.Material | THREE.Material[] | undefined;
      if (Array.isArray(material)) for (const m of material) m.dispose();
      else material?.dispose();
    });
    group.remove(child);
  }
}
