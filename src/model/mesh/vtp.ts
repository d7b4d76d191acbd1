// A reader for VTK's XML PolyData (.vtp), the format of OpenSim's bone meshes, in every encoding VTK's
// vtkXMLPolyDataWriter writes: format="ascii", "binary" (base64 inline) and "appended" (raw or base64), each
// binary one uncompressed or compressed (vtkZLibDataCompressor; LZ4 and LZMA through an injected
// decompressor), header_type UInt32 or UInt64, little- or big-endian. Pure: no DOM, no Node API; zlib goes
// through the standard DecompressionStream, which browsers and Node both have, unless another is given.
// Layout of the binary blocks: VTK's vtkXMLDataParser (ReadUncompressedData, ReadCompressedData) and the
// "VTK File Formats" guide, https://docs.vtk.org/en/latest/design_documents/VTKFileFormats.html.

/** A triangle surface: what a .vtp's Polys and Strips give. */
export interface PolyMesh {
  /** x, y, z of every point. */
  readonly positions: Float64Array;
  /** Three point indices a triangle; polygons are fanned, strips unrolled, both keeping VTK's winding. */
  readonly triangles: Uint32Array;
  /** The file's point normals (PointData's Normals), or null when it has none. */
  readonly normals: Float32Array | null;
}

/** A malformed or unsupported file; the message names the file, the element and what was wrong. */
export class VtpError extends Error {
  override name = 'VtpError';
}

/**
 * Decompresses one block. `compressor` is the VTKFile's attribute (e.g. "vtkZLibDataCompressor"),
 * `size` the block's uncompressed byte count as the file gives it.
 */
export type Decompress = (
  block: Uint8Array,
  compressor: string,
  size: number,
) => Uint8Array | Promise<Uint8Array>;

export interface VtpOptions {
  /** Named in error messages, e.g. the file name. */
  readonly name?: string;
  /** Replaces the built-in zlib (DecompressionStream); needed for LZ4 or LZMA. */
  readonly decompress?: Decompress;
}

/** zlib (RFC 1950) through the platform's DecompressionStream('deflate'), as VTK's zlib compressor writes. */
export const inflateZlib: Decompress = async (block, compressor) => {
  if (compressor !== 'vtkZLibDataCompressor')
    throw new VtpError(`compressor ${compressor} is not supported (only vtkZLibDataCompressor is built in)`);
  const stream = new Blob([block as BlobPart]).stream().pipeThrough(new DecompressionStream('deflate'));
  return new Uint8Array(await new Response(stream).arrayBuffer());
};

interface Element {
  readonly tag: string;
  readonly attrs: Readonly<Record<string, string>>;
  readonly children: Element[];
  /** Character range of the element's own text (in the XML text): from its open tag to its first child or close. */
  readonly start: number;
  end: number;
  readonly where: string;
}

const TYPE_SIZES: Readonly<Record<string, number>> = {
  Int8: 1,
  UInt8: 1,
  Int16: 2,
  UInt16: 2,
  Int32: 4,
  UInt32: 4,
  Int64: 8,
  UInt64: 8,
  Float32: 4,
  Float64: 8,
};

const decoder = new TextDecoder('latin1');

/** Parses a .vtp file's bytes into one triangle surface (all its Pieces merged). */
export async function parseVtp(bytes: Uint8Array, options: VtpOptions = {}): Promise<PolyMesh> {
  const file = options.name ?? 'vtp';
  const fail = (message: string): never => {
    throw new VtpError(`${file}: ${message}`);
  };
  // Appended raw data is binary: only the text before it is XML.
  const appendedAt = indexOf(bytes, '<AppendedData');
  const xml = decoder.decode(appendedAt >= 0 ? bytes.subarray(0, appendedAt) : bytes);
  const root = elementTree(xml, fail);
  if (root.tag !== 'VTKFile') fail(`the root element is <${root.tag}>, not <VTKFile>`);
  if (root.attrs.type !== 'PolyData') fail(`VTKFile type="${root.attrs.type ?? ''}", not PolyData`);
  const little = (root.attrs.byte_order ?? 'LittleEndian') !== 'BigEndian';
  const headerType = root.attrs.header_type ?? 'UInt32';
  if (headerType !== 'UInt32' && headerType !== 'UInt64')
    fail(`header_type="${headerType}" is not UInt32 or UInt64`);
  const headerSize = headerType === 'UInt64' ? 8 : 4;
  const compressor = root.attrs.compressor ?? null;
  const decompress = options.decompress ?? inflateZlib;
  const appended = appendedAt >= 0 ? appendedSection(bytes, appendedAt, fail) : null;

  const polyData = root.children.find((c) => c.tag === 'PolyData') ?? fail('no <PolyData> element');
  const pieces = polyData.children.filter((c) => c.tag === 'Piece');
  if (pieces.length === 0) fail('<PolyData> has no <Piece>');

  /** The values of a DataArray, as numbers, checked to hold `count` tuples (null: any whole number of them). */
  const readArray = async (array: Element, count: number | null): Promise<Float64Array> => {
    const type = array.attrs.type ?? fail(`${array.where}: no type attribute`);
    const size = TYPE_SIZES[type] ?? fail(`${array.where}: type="${type}" is not a VTK scalar type`);
    const components = Number(array.attrs.NumberOfComponents ?? '1');
    if (!Number.isInteger(components) || components < 1)
      fail(`${array.where}: NumberOfComponents="${array.attrs.NumberOfComponents}"`);
    const format = array.attrs.format ?? 'ascii';
    let values: Float64Array;
    if (format === 'ascii') {
      values = asciiNumbers(xml, array.start, array.end, `${file}: ${array.where}`);
      // As VTK reads them: into the declared type (Float32 points written with more digits are rounded).
      if (type === 'Float32') for (let k = 0; k < values.length; k++) values[k] = Math.fround(values[k]!);
    } else {
      let raw: Uint8Array;
      if (format === 'binary') {
        raw = base64Bytes(xml, array.start, array.end);
      } else if (format === 'appended') {
        if (!appended) fail(`${array.where}: format="appended" but the file has no <AppendedData>`);
        const offset = Number(array.attrs.offset ?? Number.NaN);
        if (!Number.isInteger(offset) || offset < 0)
          fail(`${array.where}: offset="${array.attrs.offset ?? ''}"`);
        raw = appended!.base64
          ? base64Bytes(appended!.text, appended!.start + offset, appended!.text.length)
          : bytes.subarray(appended!.start + offset);
      } else {
        return fail(`${array.where}: format="${format}" is not ascii, binary or appended`);
      }
      const data = await (compressor === null
        ? uncompressedBlock(raw, headerSize, little, `${file}: ${array.where}`)
        : compressedBlocks(raw, headerSize, little, compressor, decompress, `${file}: ${array.where}`));
      values = typedValues(data, type, size, little, `${file}: ${array.where}`);
    }
    if (count === null ? values.length % components !== 0 : values.length !== count * components)
      fail(`${array.where}: ${values.length} values, expected ${count ?? 'a multiple of'} x ${components}`);
    return values;
  };

  const positions: number[] = [];
  const normals: number[] = [];
  let withNormals = true;
  const triangles: number[] = [];
  for (const piece of pieces) {
    const count = (attr: string) => {
      const n = Number(piece.attrs[attr] ?? '0');
      if (!Number.isInteger(n) || n < 0) fail(`${piece.where}: ${attr}="${piece.attrs[attr]}"`);
      return n;
    };
    const points = count('NumberOfPoints');
    const base = positions.length / 3;
    const pointsElement = piece.children.find((c) => c.tag === 'Points');
    if (points > 0) {
      const array = pointsElement?.children.find((c) => c.tag === 'DataArray');
      if (!array) fail(`${piece.where}: ${points} points but no <Points><DataArray>`);
      if ((array!.attrs.NumberOfComponents ?? '1') !== '3')
        fail(`${array!.where}: points need NumberOfComponents="3"`);
      const p = await readArray(array!, points);
      for (let k = 0; k < p.length; k++) {
        if (!Number.isFinite(p[k]!)) fail(`${array!.where}: value ${k} is not a finite number`);
        positions.push(p[k]!);
      }
    }
    const pointData = piece.children.find((c) => c.tag === 'PointData');
    const normalName = pointData?.attrs.Normals;
    const normalArray = pointData?.children.find(
      (c) =>
        c.tag === 'DataArray' &&
        (normalName !== undefined ? c.attrs.Name === normalName : c.attrs.Name === 'Normals'),
    );
    if (normalArray && points > 0) {
      const n = await readArray(normalArray, points);
      for (const v of n) normals.push(v);
    } else if (points > 0) withNormals = false;

    const cells = async (
      tag: 'Polys' | 'Strips',
    ): Promise<{ connectivity: Float64Array; offsets: Float64Array } | null> => {
      const cellCount = count(tag === 'Polys' ? 'NumberOfPolys' : 'NumberOfStrips');
      if (cellCount === 0) return null;
      const el =
        piece.children.find((c) => c.tag === tag) ??
        fail(`${piece.where}: ${cellCount} ${tag} but no <${tag}>`);
      const named = (name: string) =>
        el.children.find((c) => c.tag === 'DataArray' && c.attrs.Name === name) ??
        fail(`${el.where}: no DataArray Name="${name}"`);
      const offsetsElement = named('offsets');
      // VTK 9's writer keeps the older layout: one end offset a cell; a leading 0 is accepted too.
      let offsets = await readArray(offsetsElement, null);
      if (offsets.length === cellCount + 1 && offsets[0] === 0) offsets = offsets.subarray(1);
      if (offsets.length !== cellCount)
        fail(`${offsetsElement.where}: ${offsets.length} offsets for ${cellCount} cells`);
      const connectivityElement = named('connectivity');
      const connectivity = await readArray(connectivityElement, null);
      let previous = 0;
      for (let c = 0; c < cellCount; c++) {
        const o = offsets[c]!;
        if (!Number.isInteger(o) || o < previous || o > connectivity.length)
          fail(
            `${offsetsElement.where}: offset ${c} (${o}) is out of order or past the ${connectivity.length} indices`,
          );
        previous = o;
      }
      for (let k = 0; k < connectivity.length; k++) {
        const i = connectivity[k]!;
        if (!Number.isInteger(i) || i < 0 || i >= points)
          fail(`${connectivityElement.where}: index ${i} (entry ${k}) is not one of the ${points} points`);
      }
      return { connectivity, offsets };
    };
    const polys = await cells('Polys');
    if (polys) {
      let first = 0;
      for (let c = 0; c < polys.offsets.length; c++) {
        const end = polys.offsets[c]!;
        // A polygon's fan from its first point (VTK's polygons are convex as OpenSim's meshes are).
        for (let k = first + 1; k + 1 < end; k++)
          triangles.push(
            base + polys.connectivity[first]!,
            base + polys.connectivity[k]!,
            base + polys.connectivity[k + 1]!,
          );
        first = end;
      }
    }
    const strips = await cells('Strips');
    if (strips) {
      let first = 0;
      for (let c = 0; c < strips.offsets.length; c++) {
        const end = strips.offsets[c]!;
        for (let k = first; k + 2 < end; k++) {
          const a = base + strips.connectivity[k]!;
          const b = base + strips.connectivity[k + 1]!;
          const d = base + strips.connectivity[k + 2]!;
          // Every other triangle of a strip runs the other way round.
          if ((k - first) % 2 === 0) triangles.push(a, b, d);
          else triangles.push(b, a, d);
        }
        first = end;
      }
    }
  }
  return {
    positions: Float64Array.from(positions),
    triangles: Uint32Array.from(triangles),
    normals:
      withNormals && normals.length === positions.length && normals.length > 0
        ? Float32Array.from(normals)
        : null,
  };
}

/** Index of an ASCII string in bytes, or -1. */
function indexOf(bytes: Uint8Array, text: string): number {
  const first = text.charCodeAt(0);
  outer: for (
    let i = bytes.indexOf(first);
    i >= 0 && i + text.length <= bytes.length;
    i = bytes.indexOf(first, i + 1)
  ) {
    for (let k = 1; k < text.length; k++) if (bytes[i + k] !== text.charCodeAt(k)) continue outer;
    return i;
  }
  return -1;
}

interface Appended {
  readonly base64: boolean;
  /** Byte (raw) or character (base64) index of the data's start, just past the '_'. */
  readonly start: number;
  /** The section as text (base64 only). */
  readonly text: string;
}

function appendedSection(bytes: Uint8Array, at: number, fail: (m: string) => never): Appended {
  const close = bytes.indexOf(0x3e, at);
  if (close < 0) fail('<AppendedData> is not closed');
  const tag = decoder.decode(bytes.subarray(at, close));
  const encoding = /encoding\s*=\s*"([^"]*)"/.exec(tag)?.[1] ?? 'raw';
  if (encoding !== 'raw' && encoding !== 'base64')
    fail(`<AppendedData encoding="${encoding}"> is not raw or base64`);
  const underscore = bytes.indexOf(0x5f, close);
  if (underscore < 0) fail("<AppendedData> has no '_' before its data");
  if (encoding === 'raw') return { base64: false, start: underscore + 1, text: '' };
  // The base64 text ends where the element closes.
  const text = decoder.decode(bytes.subarray(underscore + 1));
  const end = text.indexOf('<');
  return { base64: true, start: 0, text: end >= 0 ? text.slice(0, end) : text };
}

/** The element tree of the XML text (elements only; text is kept as character ranges). */
function elementTree(xml: string, fail: (m: string) => never): Element {
  const pattern = /<(\/?)([A-Za-z_][\w.:-]*)([^>]*?)(\/?)>|<\?[\s\S]*?\?>|<!--[\s\S]*?-->/g;
  const stack: Element[] = [];
  let root: Element | null = null;
  for (const m of xml.matchAll(pattern)) {
    if (m[2] === undefined) continue; // declaration or comment
    const [whole, closing, tag, rest, selfClosing] = m;
    const index = m.index;
    if (closing) {
      const open = stack.pop();
      if (!open || open.tag !== tag) fail(`</${tag}> does not close <${open?.tag ?? 'nothing'}>`);
      if (open!.children.length === 0) open!.end = index;
      continue;
    }
    const attrs: Record<string, string> = {};
    for (const a of (rest ?? '').matchAll(/([\w:.-]+)\s*=\s*(?:"([^"]*)"|'([^']*)')/g))
      attrs[a[1]!] = a[2] ?? a[3] ?? '';
    const parent = stack[stack.length - 1];
    const label = attrs.Name !== undefined ? `${tag}[${attrs.Name}]` : tag!;
    const siblings = parent ? parent.children.filter((c) => c.tag === tag).length : 0;
    const where = parent
      ? `${parent.where}/${label}${siblings > 0 && attrs.Name === undefined ? `[${siblings}]` : ''}`
      : label;
    const start = index + whole.length;
    const element: Element = { tag: tag!, attrs, children: [], start, end: start, where };
    // VTK puts child elements (InformationKey) after a DataArray's data: the text ends at the first child.
    if (parent && parent.children.length === 0) parent.end = index;
    if (parent) parent.children.push(element);
    else if (!root) root = element;
    else fail(`a second root element <${tag}>`);
    if (!selfClosing) stack.push(element);
  }
  if (!root) fail('no XML element');
  // An AppendedData section cut off before its close tag leaves VTKFile open; anything else open is an error.
  const unclosed = stack.filter((e) => e.tag !== 'VTKFile');
  if (unclosed.length > 0) fail(`<${unclosed[unclosed.length - 1]!.tag}> is not closed`);
  return root!;
}

/** Whitespace-separated numbers of xml[start, end). */
function asciiNumbers(xml: string, start: number, end: number, where: string): Float64Array {
  const words = xml.slice(start, end).trim();
  if (words === '') return new Float64Array(0);
  const parts = words.split(/\s+/);
  const out = new Float64Array(parts.length);
  for (let k = 0; k < parts.length; k++) {
    const v = Number(parts[k]);
    if (Number.isNaN(v) && parts[k] !== 'nan' && parts[k] !== 'NaN')
      throw new VtpError(`${where}: "${parts[k]}" (value ${k}) is not a number`);
    out[k] = v;
  }
  return out;
}

const BASE64 = new Int16Array(128).fill(-1);
for (const [i, c] of [...'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/'].entries())
  BASE64[c.charCodeAt(0)] = i;

/**
 * Base64 of text[start, end), whitespace skipped, each group of four decoded on its own: VTK encodes a block's
 * header and its data as separate base64 runs (each padded with '='), which then decode back to back.
 */
export function base64Bytes(text: string, start: number, end: number): Uint8Array {
  const out = new Uint8Array(Math.ceil(((end - start) * 3) / 4));
  let n = 0;
  const quad = [0, 0, 0, 0];
  let q = 0;
  let pad = 0;
  for (let i = start; i < end; i++) {
    const c = text.charCodeAt(i);
    if (c === 0x3d) {
      quad[q++] = 0;
      pad++;
    } else {
      const v = c < 128 ? BASE64[c]! : -1;
      if (v < 0) {
        if (c === 0x20 || c === 0x0a || c === 0x0d || c === 0x09) continue;
        throw new VtpError(`"${text[i]}" at character ${i - start} is not base64`);
      }
      if (pad > 0) throw new VtpError(`base64 data after '=' padding at character ${i - start}`);
      quad[q++] = v;
    }
    if (q === 4) {
      const bits = (quad[0]! << 18) | (quad[1]! << 12) | (quad[2]! << 6) | quad[3]!;
      out[n++] = bits >>> 16;
      if (pad < 2) out[n++] = (bits >>> 8) & 0xff;
      if (pad < 1) out[n++] = bits & 0xff;
      q = 0;
      pad = 0;
    }
  }
  if (q !== 0) throw new VtpError(`base64 data ends in the middle of a group (${q} of 4 characters)`);
  return out.subarray(0, n);
}

function readHeader(raw: Uint8Array, at: number, size: number, little: boolean, where: string): number {
  if (at + size > raw.length) throw new VtpError(`${where}: the data ends inside its header`);
  const view = new DataView(raw.buffer, raw.byteOffset + at, size);
  const v = size === 8 ? Number(view.getBigUint64(0, little)) : view.getUint32(0, little);
  if (!Number.isSafeInteger(v)) throw new VtpError(`${where}: header value ${v} is too large`);
  return v;
}

/** An uncompressed block: its byte count (header_type), then the bytes. */
function uncompressedBlock(raw: Uint8Array, headerSize: number, little: boolean, where: string): Uint8Array {
  const length = readHeader(raw, 0, headerSize, little, where);
  if (headerSize + length > raw.length)
    throw new VtpError(
      `${where}: the header says ${length} bytes, the data holds ${raw.length - headerSize}`,
    );
  return raw.subarray(headerSize, headerSize + length);
}

/**
 * A compressed array: [number of blocks, block size, size of the last block (0: a full one), each block's
 * compressed size] (header_type each), then the compressed blocks back to back.
 */
async function compressedBlocks(
  raw: Uint8Array,
  headerSize: number,
  little: boolean,
  compressor: string,
  decompress: Decompress,
  where: string,
): Promise<Uint8Array> {
  const blocks = readHeader(raw, 0, headerSize, little, where);
  const blockSize = readHeader(raw, headerSize, headerSize, little, where);
  const lastSize = readHeader(raw, 2 * headerSize, headerSize, little, where);
  const sizes: number[] = [];
  for (let b = 0; b < blocks; b++)
    sizes.push(readHeader(raw, (3 + b) * headerSize, headerSize, little, where));
  const total = blocks === 0 ? 0 : (blocks - 1) * blockSize + (lastSize === 0 ? blockSize : lastSize);
  const out = new Uint8Array(total);
  let at = (3 + blocks) * headerSize;
  let written = 0;
  for (let b = 0; b < blocks; b++) {
    const size = sizes[b]!;
    if (at + size > raw.length) throw new VtpError(`${where}: compressed block ${b} runs past the data`);
    const expected = b === blocks - 1 && lastSize !== 0 ? lastSize : blockSize;
    let block: Uint8Array;
    try {
      block = await decompress(raw.subarray(at, at + size), compressor, expected);
    } catch (e) {
      throw new VtpError(
        `${where}: block ${b} does not decompress: ${e instanceof Error ? e.message : String(e)}`,
      );
    }
    if (block.length !== expected)
      throw new VtpError(
        `${where}: block ${b} decompressed to ${block.length} bytes, the header says ${expected}`,
      );
    out.set(block, written);
    written += expected;
    at += size;
  }
  return out;
}

function typedValues(
  data: Uint8Array,
  type: string,
  size: number,
  little: boolean,
  where: string,
): Float64Array {
  if (data.length % size !== 0)
    throw new VtpError(`${where}: ${data.length} bytes is not a whole number of ${type}`);
  const n = data.length / size;
  const view = new DataView(data.buffer, data.byteOffset, data.length);
  const out = new Float64Array(n);
  const read: (at: number) => number = {
    Int8: (a: number) => view.getInt8(a),
    UInt8: (a: number) => view.getUint8(a),
    Int16: (a: number) => view.getInt16(a, little),
    UInt16: (a: number) => view.getUint16(a, little),
    Int32: (a: number) => view.getInt32(a, little),
    UInt32: (a: number) => view.getUint32(a, little),
    Int64: (a: number) => Number(view.getBigInt64(a, little)),
    UInt64: (a: number) => Number(view.getBigUint64(a, little)),
    Float32: (a: number) => view.getFloat32(a, little),
    Float64: (a: number) => view.getFloat64(a, little),
  }[type]!;
  for (let k = 0; k < n; k++) out[k] = read(k * size);
  return out;
}
