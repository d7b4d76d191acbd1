// The page's layouts, chosen by the screen (style.css holds the same media queries; a test checks they match):
// the desktop's view beside the panel; on a narrow or touch screen a drawer the panel slides into beside the
// view; on a phone a bottom sheet under it. The drawer and the sheet start closed on those screens, so the body
// has the screen; one button opens and closes them (Escape closes them too).

/** Narrow screens and touch tablets: the panel is a drawer (or, on a phone, a bottom sheet), closed at start. */
export const DRAWER_QUERY = '(max-width: 820px), (pointer: coarse) and (max-width: 1100px)';
/** Phones: the drawer is a bottom sheet. */
export const SHEET_QUERY = '(max-width: 600px)';

/** A phone on its side (within the drawer layouts): the readouts go beside the view. */
export const SHORT_QUERY = '(max-height: 500px) and (min-width: 601px)';

export type PanelState = 'open' | 'closed';

/** The panel at start: closed where it is a drawer (the body first), open beside the view on a desktop. */
export function initialPanelState(drawer: boolean): PanelState {
  return drawer ? 'closed' : 'open';
}

/** The toggle's label for a state: what a press does. */
export function toggleLabel(state: PanelState): string {
  return state === 'open' ? 'Close controls' : 'Controls';
}

/**
 * The drawer's button: `data-panel` on the app (style.css shows or hides the panel by it), `aria-expanded` on
 * the button. Going from a desktop to a drawer layout (a window narrowed, a tablet turned) closes it.
 */
export class Drawer {
  private state: PanelState;
  private readonly disposers: (() => void)[] = [];

  constructor(
    private readonly app: HTMLElement,
    private readonly toggle: HTMLButtonElement,
    private readonly drawer: MediaQueryList,
  ) {
    this.state = initialPanelState(drawer.matches);
    this.show();
    const onClick = () => this.set(this.state === 'open' ? 'closed' : 'open');
    const onKey = (e: KeyboardEvent) => {
      if (e.key === 'Escape' && this.drawer.matches && this.state === 'open') {
        this.set('closed');
        this.toggle.focus();
      }
    };
    const onMedia = () => {
      if (this.drawer.matches) this.set('closed');
    };
    toggle.addEventListener('click', onClick);
    app.ownerDocument.addEventListener('keydown', onKey);
    drawer.addEventListener('change', onMedia);
    this.disposers.push(
      () => toggle.removeEventListener('click', onClick),
      () => app.ownerDocument.removeEventListener('keydown', onKey),
      () => drawer.removeEventListener('change', onMedia),
    );
  }

  get open(): boolean {
    return this.state === 'open';
  }

  set(state: PanelState): void {
    this.state = state;
    this.show();
  }

  private show(): void {
    this.app.dataset.panel = this.state;
    this.toggle.setAttribute('aria-expanded', String(this.state === 'open'));
    this.toggle.textContent = toggleLabel(this.state);
  }

  dispose(): void {
    for (const d of this.disposers) d();
  }
}
