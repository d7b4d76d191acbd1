// A small element tree over fast-xml-parser's order-preserving output, with the typed readers the .osim
// parser needs. Order matters: a muscle's path points (PathPoint, ConditionalPathPoint, MovingPathPoint)
// are interleaved, so grouping children by tag name would lose the path order.
import { XMLParser, XMLValidator } from 'fast-xml-parser';

export interface XmlNode {
  tag: string;
  attrs: Record<string, string>;
  children: XmlNode[];
  /** Concatenated text content of this element (trimmed), '' when it has none. */
  text: string;
  /** Where the element sits, e.g. "Model/BodySet/objects/Body[pelvis]", for error messages. */
  where: string;
}

/** A structural problem in the .osim file; the message names the element's place. */
export class OsimError extends Error {
  override name = 'OsimError';
}

type Ordered = Record<string, unknown>;

const parser = new XMLParser({
  preserveOrder: true,
  ignoreAttributes: false,
  attributeNamePrefix: '',
  parseTagValue: false,
  parseAttributeValue: false,
  trimValues: true,
});

export function readXml(xml: string): XmlNode {
  // The parser itself tolerates mismatched tags; the validator does not.
  const valid = XMLValidator.validate(xml);
  if (valid !== true) {
    throw new OsimError(
      `not well-formed XML: ${valid.err.msg} (line ${valid.err.line}, column ${valid.err.col})`,
    );
  }
  const top = parser.parse(xml) as Ordered[];
  const roots = top.map((o) => toNode(o, '')).filter((n): n is XmlNode => n !== null && n.tag !== '?xml');
  const root = roots[0];
  if (!root) throw new OsimError('no root element in the XML');
  return root;
}

function toNode(entry: Ordered, parentWhere: string): XmlNode | null {
  const tag = Object.keys(entry).find((k) => k !== ':@');
  if (tag === undefined || tag === '#text') return null;
  const attrs = (entry[':@'] ?? {}) as Record<string, string>;
  const label = attrs.name !== undefined ? `${tag}[${attrs.name}]` : tag;
  const where = parentWhere ? `${parentWhere}/${label}` : label;
  const raw = (entry[tag] ?? []) as Ordered[];
  const children: XmlNode[] = [];
  const texts: string[] = [];
  for (const c of raw) {
    if ('#text' in c) texts.push(String(c['#text']));
    else {
      const n = toNode(c, where);
      if (n) children.push(n);
    }
  }
  return { tag, attrs, children, text: texts.join(' ').trim(), where };
}

export function optChild(node: XmlNode, tag: string): XmlNode | undefined {
  return node.children.find((c) => c.tag === tag);
}

export function child(node: XmlNode, tag: string): XmlNode {
  const c = optChild(node, tag);
  if (!c) throw new OsimError(`${node.where}: missing <${tag}>`);
  return c;
}

/** Follows a chain of tags, e.g. path(model, 'BodySet', 'objects'). */
export function path(node: XmlNode, ...tags: string[]): XmlNode {
  return tags.reduce(child, node);
}

export function nameOf(node: XmlNode): string {
  const n = node.attrs.name;
  if (!n) throw new OsimError(`${node.where}: <${node.tag}> has no name attribute`);
  return n;
}

export function text(node: XmlNode, tag: string): string {
  return child(node, tag).text;
}

export function numbers(node: XmlNode, tag: string): number[] {
  const c = child(node, tag);
  if (c.text === '') return [];
  return c.text.split(/\s+/).map((s) => {
    const x = Number(s);
    if (!Number.isFinite(x)) throw new OsimError(`${c.where}: "${s}" is not a number`);
    return x;
  });
}

export function number(node: XmlNode, tag: string): number {
  const xs = numbers(node, tag);
  if (xs.length !== 1) throw new OsimError(`${node.where}/${tag}: expected one number, found ${xs.length}`);
  return xs[0]!;
}

export function optNumber(node: XmlNode, tag: string): number | undefined {
  return optChild(node, tag) ? number(node, tag) : undefined;
}

export function vec3(node: XmlNode, tag: string): [number, number, number] {
  const xs = numbers(node, tag);
  if (xs.length !== 3) throw new OsimError(`${node.where}/${tag}: expected 3 numbers, found ${xs.length}`);
  return [xs[0]!, xs[1]!, xs[2]!];
}

export function pair(node: XmlNode, tag: string): [number, number] {
  const xs = numbers(node, tag);
  if (xs.length !== 2) throw new OsimError(`${node.where}/${tag}: expected 2 numbers, found ${xs.length}`);
  return [xs[0]!, xs[1]!];
}

export function bool(node: XmlNode, tag: string): boolean {
  const t = text(node, tag).toLowerCase();
  if (t === 'true') return true;
  if (t === 'false') return false;
  throw new OsimError(`${node.where}/${tag}: "${t}" is not true/false`);
}

/** The last segment of an OpenSim component path: "/jointset/knee_r/knee_angle_r" -> "knee_angle_r". */
export function lastSegment(componentPath: string): string {
  const parts = componentPath.split('/').filter((p) => p !== '');
  return parts[parts.length - 1] ?? '';
}

/** An Actuator control bound, `fallback` when absent; an infinite one ("-Inf", "inf", ...) becomes undefined. */
export function optControl(m: XmlNode, tag: string, fallback: number | undefined): number | undefined {
  const c = optChild(m, tag);
  if (!c) return fallback;
  if (/^[+-]?inf(inity)?$/i.test(c.text)) return undefined;
  return number(m, tag);
}

/** The object without its undefined entries (so the JSON carries only what is set). */
export function definedOnly<T extends Record<string, number | undefined>>(o: T): { [K in keyof T]?: number } {
  const out: { [K in keyof T]?: number } = {};
  for (const k of Object.keys(o) as (keyof T)[]) if (o[k] !== undefined) out[k] = o[k];
  return out;
}
