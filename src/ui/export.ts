// The Export folder: the run so far as OpenSim files (coordinates .mot in degrees, the full states .sto) and
// as CSV, all from the worker's recording (the page only sees sampled frames), written by src/model/motion/;
// a PNG screenshot of the view; a WebM video of the view (MediaRecorder on the canvas's captureStream).
import type { Controller, default as GUI } from 'lil-gui';
import type { Recording, SimConfig } from '../host/protocol.ts';
import { samplesCsv } from '../model/motion/csv.ts';
import { motColumns, writeMot } from '../model/motion/mot.ts';
import { fiberStateName, type StatesModel, writeSto } from '../model/motion/sto.ts';
import type { Coordinate } from '../model/schema.ts';

/** Frames per second of the video (the app draws at most one frame per simulation frame, ~60 a second). */
export const VIDEO_FPS = 30;
/** Downloaded files' names, by what they hold. */
export const FILE_NAMES = {
  mot: 'musclepose-coordinates.mot',
  sto: 'musclepose-states.sto',
  csv: 'musclepose-run.csv',
  png: 'musclepose-view.png',
  webm: 'musclepose-view.webm',
} as const;
/** WebM codecs asked of MediaRecorder, best first. */
const WEBM_TYPES = ['video/webm;codecs=vp9', 'video/webm;codecs=vp8', 'video/webm'];

export interface ExportSource {
  /** The run so far, from the worker. */
  recording(): Promise<Recording>;
  /** The model's coordinates (joints, motion types, defaults) for the files' columns. */
  readonly coordinates: readonly Coordinate[];
  /** The muscles the run's muscle model runs (names, F_max), for the states file. */
  statesModel(config: SimConfig): StatesModel;
  /** The view's canvas, and a draw of it now (a screenshot reads it in the same task). */
  readonly canvas: HTMLCanvasElement;
  drawNow(): void;
}

export class Exporter {
  private video: { recorder: MediaRecorder; chunks: Blob[] } | null = null;
  private readonly videoButton: Controller;
  /** What the last export did, or why it failed (data-role="export-note"). */
  private readonly status: HTMLElement;

  constructor(
    folder: GUI,
    private readonly source: ExportSource,
  ) {
    const add = (label: string, role: string, action: () => void) => {
      const c = folder.add({ [role]: action }, role).name(label);
      c.domElement.dataset.role = role;
      return c;
    };
    add('Coordinates (.mot)', 'export-mot', () => void this.file('mot'));
    add('States (.sto)', 'export-sto', () => void this.file('sto'));
    add("Plots' data (.csv)", 'export-csv', () => void this.file('csv'));
    add('Screenshot (.png)', 'export-png', () => this.screenshot());
    this.videoButton = add('Start video (.webm)', 'export-video', () => this.toggleVideo());
    this.videoButton.domElement.dataset.recording = 'false';
    const doc = folder.domElement.ownerDocument;
    const p = doc.createElement('p');
    p.className = 'pattern-note';
    p.textContent =
      'The run so far from t = 0 (the last 5 minutes at most), sampled every 0.01 s. The .mot and .sto open in OpenSim with gait2392 (states: its 230 state variables).';
    this.status = doc.createElement('p');
    this.status.className = 'pattern-note';
    this.status.dataset.role = 'export-note';
    folder.$children.append(p, this.status);
  }

  private note(text: string): void {
    this.status.textContent = text;
  }

  private async file(kind: 'mot' | 'sto' | 'csv'): Promise<void> {
    const r = await this.source.recording();
    let text: string;
    try {
      if (kind === 'mot') {
        text = writeMot('musclepose coordinates', r, motColumns(r.coordinates, this.source.coordinates));
      } else if (kind === 'sto') {
        text = writeSto(
          'musclepose states',
          this.source.statesModel(r.config),
          r,
          fiberStateName(r.config.muscleModel),
        );
      } else {
        text = samplesCsv(r);
      }
    } catch (e) {
      this.note(`Export failed: ${e instanceof Error ? e.message : String(e)}`);
      return;
    }
    const type = kind === 'csv' ? 'text/csv' : 'text/plain';
    download(this.source.canvas.ownerDocument, FILE_NAMES[kind], new Blob([text], { type }));
    const from = r.count > 0 ? r.time[0]! : 0;
    const to = r.count > 0 ? r.time[r.count - 1]! : 0;
    const cut = r.dropped > 0 ? ` (the first ${r.dropped} samples went: the recording keeps 5 minutes)` : '';
    this.note(`Exported ${r.count} samples, t = ${from.toFixed(2)}..${to.toFixed(2)} s${cut}.`);
  }

  private screenshot(): void {
    const canvas = this.source.canvas;
    this.source.drawNow();
    canvas.toBlob((blob) => {
      if (blob) download(canvas.ownerDocument, FILE_NAMES.png, blob);
      else this.note('The screenshot failed: the browser gave no image of the view.');
    }, 'image/png');
  }

  private toggleVideo(): void {
    if (this.video) {
      this.video.recorder.stop();
      return;
    }
    const canvas = this.source.canvas;
    const win = canvas.ownerDocument.defaultView;
    const Recorder = win?.MediaRecorder;
    if (!Recorder || typeof canvas.captureStream !== 'function') {
      this.note('This browser cannot record the view (it has no MediaRecorder or canvas.captureStream).');
      return;
    }
    const mimeType = WEBM_TYPES.find((t) => Recorder.isTypeSupported(t));
    if (!mimeType) {
      this.note('This browser cannot record WebM video.');
      return;
    }
    const recorder = new Recorder(canvas.captureStream(VIDEO_FPS), { mimeType });
    const video = { recorder, chunks: [] as Blob[] };
    recorder.addEventListener('dataavailable', (e) => {
      if (e.data.size > 0) video.chunks.push(e.data);
    });
    recorder.addEventListener('stop', () => {
      for (const t of recorder.stream.getTracks()) t.stop();
      this.video = null;
      this.setVideoLabel(false);
      const blob = new Blob(video.chunks, { type: 'video/webm' });
      if (blob.size === 0) this.note('The video is empty: the view was not drawn while it recorded.');
      else download(canvas.ownerDocument, FILE_NAMES.webm, blob);
    });
    recorder.start(1000);
    this.video = video;
    this.setVideoLabel(true);
    this.source.drawNow();
  }

  private setVideoLabel(recording: boolean): void {
    this.videoButton.domElement.dataset.recording = String(recording);
    this.videoButton.name(recording ? 'Stop video (.webm)' : 'Start video (.webm)');
  }

  dispose(): void {
    if (this.video) this.video.recorder.stop();
  }
}

/** Saves `blob` as a file named `name` (a link clicked; its object URL freed once the download has it). */
function download(doc: Document, name: string, blob: Blob): void {
  const url = URL.createObjectURL(blob);
  const a = doc.createElement('a');
  a.href = url;
  a.download = name;
  a.style.display = 'none';
  doc.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 60_000);
}
