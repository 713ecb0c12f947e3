// The exercise's heads-up display, in the DOM over the canvas: the tool picker (bottom),
// the measures (left: blood lost, rate now, time, each bleed's VIBe grade), a scenario's
// brief before it starts, and the summary at the end.
import type { Exercise, Summary, Wound } from "./Exercise.js";
import { vibeNames } from "../core/stream.js";
import { clock, ml, mlPerMin } from "./format.js";
import { bleedLabel } from "./presets.js";
import type { Scenario } from "./scenario.js";
import { TOOLS, type ToolName } from "./tools.js";
import { HUD_CSS } from "./hudStyle.js";

export interface HudActions {
  pickTool(tool: ToolName): void;
  remove(wound: Wound): void;
  undo(): void;
  resetCamera(): void;
  start(): void;
  download(): void;
  again(): void;
  closeSummary(): void;
}

const STATE_LABEL: Record<Wound["state"], string> = {
  bleeding: "",
  pressed: "pressure held",
  clipped: "clipped",
  cauterized: "cauterized",
  removed: "removed",
};

export class Hud {
  readonly root: HTMLElement;
  /** The panel of measures over the canvas's left side (the demo frames the organ clear of it). */
  readonly measures: HTMLElement;
  private readonly actions: HudActions;
  private readonly toolButtons = new Map<ToolName, HTMLButtonElement>();
  private readonly lost: HTMLElement;
  private readonly rate: HTMLElement;
  private readonly time: HTMLElement;
  private readonly bleeds: HTMLElement;
  private readonly holding: HTMLElement;
  private readonly intro: HTMLElement;
  private readonly summary: HTMLElement;
  private bleedsKey = "";

  constructor(parent: HTMLElement, actions: HudActions) {
    this.actions = actions;
    const style = document.createElement("style");
    style.textContent = HUD_CSS;
    document.head.appendChild(style);
    this.root = el("div", { id: "hud" });
    const panel = el("section", { id: "measures", "aria-label": "exercise measures" });
    this.measures = panel;
    this.lost = measure(panel, "blood lost");
    this.rate = measure(panel, "bleeding now");
    this.time = measure(panel, "since first cut");
    this.bleeds = el("ol", { id: "bleeds" });
    this.holding = el("div", { id: "holding" });
    panel.append(this.bleeds, this.holding);
    const bar = el("nav", { id: "tools", "aria-label": "tools" });
    for (const t of TOOLS) {
      const b = el("button", { type: "button", "data-tool": t.name, title: `${t.hint} (key ${t.key.toUpperCase()})` });
      b.append(el("span", { class: "label" }, t.label), el("kbd", {}, t.key.toUpperCase()));
      b.addEventListener("click", () => actions.pickTool(t.name));
      this.toolButtons.set(t.name, b as HTMLButtonElement);
      bar.append(b);
    }
    bar.append(el("span", { class: "sep" }));
    bar.append(button("undo cut", "Z", "take the last cut away (key Z)", () => actions.undo()));
    bar.append(button("reset view", "0", "camera back to the start (key 0)", () => actions.resetCamera()));
    this.intro = el("div", { id: "intro", class: "card", hidden: "" });
    this.summary = el("div", { id: "summary", class: "card", role: "dialog", hidden: "" });
    // The measures, and under them the brief or the summary: one column, never overlapping.
    const column = el("div", { id: "hud-column" });
    column.append(panel, this.intro, this.summary);
    this.root.append(column, bar);
    parent.append(this.root);
  }

  setTool(tool: ToolName): void {
    for (const [name, b] of this.toolButtons) b.setAttribute("aria-pressed", String(name === tool));
  }

  /** The measures of `exercise` now. */
  update(ex: Exercise): void {
    const totals = ex.currentTotals;
    this.lost.textContent = ml(totals.lostMl);
    this.rate.textContent = mlPerMin(ex.rateNow);
    const limit = Number.isFinite(ex.info.timeLimit) ? ` / ${clock(ex.info.timeLimit)}` : "";
    this.time.textContent = clock(ex.elapsed) + limit;
    this.updateBleeds(ex.wounds);
    const h = ex.holding;
    this.holding.textContent =
      h?.tool === "gauze"
        ? `gauze ${Math.round(h.full * 100)}% full${h.full >= 1 ? ": lift and press again for a fresh one" : ""}`
        : h?.tool === "suction"
          ? `suction on · ${ml(totals.suctionedMl)} taken`
          : h?.tool === "pressure"
            ? "pressure held"
            : "";
  }

  showIntro(scenario: Scenario): void {
    this.intro.replaceChildren(
      el("h2", {}, scenario.name),
      el("p", {}, scenario.description),
      el(
        "p",
        { class: "small" },
        `${scenario.cuts.length} bleed${scenario.cuts.length === 1 ? "" : "s"} · time limit ${clock(scenario.timeLimit)}`,
      ),
      button("start", "", "start the scenario", () => this.actions.start(), "primary"),
    );
    this.intro.hidden = false;
  }

  hideIntro(): void {
    this.intro.hidden = true;
  }

  showSummary(summary: Summary, ex: Exercise): void {
    const t = summary.totals;
    const actions = Object.entries(t.actions)
      .map(([tool, n]) => `${tool} ${n}`)
      .join(" · ");
    const title =
      summary.reason === "haemostasis" ? "Haemostasis" : summary.reason === "time limit" ? "Time is up" : "Finished";
    const rows: [string, string, string][] = [
      [
        "time to haemostasis",
        summary.haemostasisSeconds === null ? "not reached" : clock(summary.haemostasisSeconds),
        "haemostasis",
      ],
      ["total blood loss", ml(t.lostMl), "lost"],
      ["suction time", `${t.suctionSeconds.toFixed(1)} s`, "suction-time"],
      ["taken by suction", ml(t.suctionedMl), "suctioned"],
      ["soaked by gauze", ml(t.gauzeMl), "gauze"],
      ["tool actions", actions || "none", "actions"],
    ];
    const table = el("dl", {});
    for (const [name, value, key] of rows) table.append(el("dt", {}, name), el("dd", { "data-total": key }, value));
    const row = el("div", { class: "row" });
    row.append(
      button("download log", "", "the event log, JSON lines (bloodstream simulate MODEL --script LOG)", () =>
        this.actions.download(),
      ),
      button("try again", "", "the same scenario from the start", () => this.actions.again(), "primary"),
      button("close", "", "back to the organ", () => this.actions.closeSummary()),
    );
    this.summary.replaceChildren(
      el("h2", {}, title),
      el("p", { class: "small" }, ex.info.scenario ? `scenario: ${ex.info.scenario}` : "free practice"),
      table,
      row,
    );
    this.summary.hidden = false;
  }

  hideSummary(): void {
    this.summary.hidden = true;
  }

  private updateBleeds(wounds: readonly Wound[]): void {
    const shown = wounds.filter((w) => w.state !== "removed");
    const key = shown.map((w) => `${w.number}:${w.state}:${w.grade}:${w.rate.toFixed(1)}`).join("|");
    if (key === this.bleedsKey) return;
    this.bleedsKey = key;
    this.bleeds.replaceChildren(
      ...shown.map((w) => {
        const li = el("li", { "data-grade": String(w.grade), "data-state": w.state });
        li.append(
          el("span", { class: "grade", title: `VIBe grade ${w.grade}: ${vibeNames()[w.grade]}` }, String(w.grade)),
          el("span", { class: "what" }, `#${w.number} ${bleedLabel(w.type)}`),
          el("span", { class: "rate" }, STATE_LABEL[w.state] || mlPerMin(w.rate)),
        );
        const remove = button("×", "", `remove cut #${w.number} and its blood`, () => this.actions.remove(w), "remove");
        li.append(remove);
        return li;
      }),
    );
  }
}

function el(tag: string, attrs: Record<string, string>, text?: string): HTMLElement {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text !== undefined) e.textContent = text;
  return e;
}

function button(label: string, key: string, title: string, onClick: () => void, cls = ""): HTMLButtonElement {
  const b = el("button", { type: "button", title, class: cls }) as HTMLButtonElement;
  b.append(el("span", { class: "label" }, label));
  if (key) b.append(el("kbd", {}, key));
  b.addEventListener("click", onClick);
  return b;
}

function measure(parent: HTMLElement, name: string): HTMLElement {
  const value = el("span", { class: "value" }, "–");
  const row = el("div", { class: "measure" });
  row.append(el("span", { class: "name" }, name), value);
  parent.append(row);
  return value;
}
