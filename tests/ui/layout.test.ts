import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import {
  DRAWER_QUERY,
  Drawer,
  initialPanelState,
  SHEET_QUERY,
  SHORT_QUERY,
  toggleLabel,
} from '../../src/ui/layout.ts';

const CSS = readFileSync(join(import.meta.dirname, '..', '..', 'src', 'ui', 'style.css'), 'utf8');

/** The few DOM members Drawer uses, on Node's EventTarget. */
function fakes(matches: boolean) {
  const doc = new EventTarget();
  const app = { dataset: {} as Record<string, string>, ownerDocument: doc };
  const attributes: Record<string, string> = {};
  let focused = 0;
  const toggle = Object.assign(new EventTarget(), {
    textContent: '',
    setAttribute: (k: string, v: string) => {
      attributes[k] = v;
    },
    focus: () => {
      focused++;
    },
  });
  const media = Object.assign(new EventTarget(), { matches });
  const drawer = new Drawer(
    app as unknown as HTMLElement,
    toggle as unknown as HTMLButtonElement,
    media as unknown as MediaQueryList,
  );
  const key = (k: string) => doc.dispatchEvent(Object.assign(new Event('keydown'), { key: k }));
  return { app, toggle, attributes, media, drawer, key, focused: () => focused };
}

describe('layout', () => {
  it('style.css lays out by the same media queries', () => {
    expect(CSS).toContain(`@media ${DRAWER_QUERY} {`);
    expect(CSS).toContain(`@media ${SHEET_QUERY} {`);
    expect(CSS).toContain(`@media ${DRAWER_QUERY} {\n  @media ${SHORT_QUERY} {`);
  });

  it('the panel starts closed where it is a drawer, open beside the view on a desktop', () => {
    expect(initialPanelState(true)).toBe('closed');
    expect(initialPanelState(false)).toBe('open');
    expect(toggleLabel('closed')).toBe('Controls');
    expect(toggleLabel('open')).toBe('Close controls');
  });

  it('the button opens and closes the drawer; Escape closes it and gives the button the focus', () => {
    const f = fakes(true);
    expect(f.app.dataset.panel).toBe('closed');
    expect(f.attributes['aria-expanded']).toBe('false');
    expect(f.toggle.textContent).toBe('Controls');
    f.toggle.dispatchEvent(new Event('click'));
    expect(f.drawer.open).toBe(true);
    expect(f.app.dataset.panel).toBe('open');
    expect(f.attributes['aria-expanded']).toBe('true');
    expect(f.toggle.textContent).toBe('Close controls');
    f.key('a');
    expect(f.drawer.open).toBe(true);
    f.key('Escape');
    expect(f.drawer.open).toBe(false);
    expect(f.focused()).toBe(1);
    f.drawer.dispose();
    f.toggle.dispatchEvent(new Event('click'));
    expect(f.drawer.open).toBe(false);
  });

  it('on a desktop Escape leaves the panel; turning into a drawer layout closes it', () => {
    const f = fakes(false);
    expect(f.drawer.open).toBe(true);
    f.key('Escape');
    expect(f.drawer.open).toBe(true);
    f.media.matches = true;
    f.media.dispatchEvent(new Event('change'));
    expect(f.drawer.open).toBe(false);
    expect(f.app.dataset.panel).toBe('closed');
  });
});
