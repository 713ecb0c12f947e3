// Load progress over an organ's view, shared by the demo and <bloodstream-organ>: a thin
// bar and a label ("loading 40 %", "building the surface"). Styled through the element's
// style properties (CSSOM), which a strict CSP allows.
import type { LoadPhase, LoadProgress } from "../core/fetch.js";

const LABELS: Record<LoadPhase, string> = { fetch: "loading", build: "building the surface", adopt: "preparing" };

/** Where each phase starts and ends on the bar (fetching is quick; building is most of it). */
const SPANS: Record<LoadPhase, [number, number]> = { fetch: [0, 0.3], build: [0.3, 0.95], adopt: [0.95, 1] };

export class LoadProgressBar {
  /** `role="progressbar"`; `data-phase` is the phase shown. */
  readonly element = document.createElement("div");
  private readonly fill = document.createElement("div");
  private readonly label = document.createElement("div");

  constructor(parent: HTMLElement | ShadowRoot) {
    const e = this.element;
    e.setAttribute("part", "progress");
    e.setAttribute("role", "progressbar");
    e.setAttribute("aria-valuemin", "0");
    e.setAttribute("aria-valuemax", "100");
    Object.assign(e.style, {
      position: "absolute",
      left: "50%",
      bottom: "12%",
      width: "40%",
      transform: "translateX(-50%)",
      font: "12px system-ui, sans-serif",
      color: "#ddd",
      textAlign: "center",
      pointerEvents: "none",
    });
    const track = document.createElement("div");
    Object.assign(track.style, { height: "4px", background: "rgba(255,255,255,0.2)", borderRadius: "2px" });
    Object.assign(this.fill.style, { height: "100%", width: "0%", background: "#c33", borderRadius: "2px" });
    track.append(this.fill);
    e.append(this.label, track);
    e.hidden = true;
    parent.append(e);
  }

  /** Shows where a load is. */
  show({ phase, fraction }: LoadProgress): void {
    const [start, end] = SPANS[phase];
    const known = Number.isFinite(fraction);
    const overall = start + (end - start) * (known ? fraction : 0);
    this.element.hidden = false;
    this.element.dataset.phase = phase;
    this.element.setAttribute("aria-valuenow", String(Math.round(overall * 100)));
    this.fill.style.width = `${(overall * 100).toFixed(1)}%`;
    this.label.textContent =
      phase === "fetch" && known ? `${LABELS.fetch} ${Math.round(fraction * 100)} %` : LABELS[phase];
  }

  hide(): void {
    this.element.hidden = true;
  }

  dispose(): void {
    this.element.remove();
  }
}
