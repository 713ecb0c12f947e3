// The element's shadow styles, as a constructable stylesheet: no <style> element, so a
// page whose Content-Security-Policy has no 'unsafe-inline' in style-src needs nothing extra.
const CSS = `
  :host {
    display: block;
    position: relative;
    width: 100%;
    height: 360px;
    overflow: hidden;
    background: var(--bloodstream-background, #16191d);
    color: #e8e2dc;
    font: 14px/1.4 system-ui, sans-serif;
    contain: content;
  }
  :host([hidden]) { display: none; }
  canvas { position: absolute; inset: 0; display: block; width: 100%; height: 100%; touch-action: none; }
  .status { position: absolute; left: 10px; top: 8px; color: #a9a39d; pointer-events: none; }
  .error {
    position: absolute;
    left: 10px;
    right: 10px;
    bottom: 10px;
    padding: 8px 12px;
    background: #5a1717;
    border: 1px solid #a33;
    border-radius: 4px;
    white-space: pre-wrap;
    overflow-wrap: anywhere;
  }
  [hidden] { display: none; }
`;

let sheet: CSSStyleSheet | null = null;

/** One sheet shared by every element (made on first use, so importing this module touches no DOM). */
export function elementStyles(): CSSStyleSheet {
  if (!sheet) {
    sheet = new CSSStyleSheet();
    sheet.replaceSync(CSS);
  }
  return sheet;
}
