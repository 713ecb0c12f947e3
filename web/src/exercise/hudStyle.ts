// The HUD's look: dark glass panels that keep the organ in view, large numbers, the VIBe
// grade as a coloured badge (green 0 … deep red 4).
export const HUD_CSS = `
#hud { position: fixed; inset: 0; pointer-events: none; font: 14px/1.35 system-ui, sans-serif; color: #ece6e0; }
#hud > *, #hud-column > * { pointer-events: auto; }
#hud-column { position: absolute; left: 12px; top: var(--hud-top, 44px); display: flex; flex-direction: column; align-items: flex-start; gap: 8px; pointer-events: none; max-height: calc(100% - 120px); }
#hud .card, #measures, #tools { background: rgba(22, 25, 29, 0.86); border: 1px solid #3a4047; border-radius: 8px; }
#measures { width: 270px; box-sizing: border-box; padding: 10px 12px; }
#measures .measure { display: flex; justify-content: space-between; align-items: baseline; }
#measures .name { color: #a9a39d; }
#measures .value { font-size: 20px; font-weight: 600; font-variant-numeric: tabular-nums; }
#bleeds { list-style: none; margin: 8px 0 0; padding: 0; }
#bleeds li { display: grid; grid-template-columns: 22px 1fr auto 22px; gap: 6px; align-items: center; padding: 3px 0; border-top: 1px solid #30353b; }
#bleeds .grade { display: inline-grid; place-items: center; width: 20px; height: 20px; border-radius: 50%; font-weight: 700; color: #111; }
#bleeds li[data-grade="0"] .grade { background: #7cc47f; }
#bleeds li[data-grade="1"] .grade { background: #e2d36b; }
#bleeds li[data-grade="2"] .grade { background: #f0a34a; }
#bleeds li[data-grade="3"] .grade { background: #e0573f; color: #fff; }
#bleeds li[data-grade="4"] .grade { background: #a3162a; color: #fff; }
#bleeds .rate { color: #cfc8c1; font-variant-numeric: tabular-nums; }
#bleeds li:not([data-state="bleeding"]) .rate { color: #8fd49a; }
#bleeds button.remove { padding: 0 4px; min-width: 0; background: none; border: none; color: #a9a39d; font-size: 16px; }
#holding { margin-top: 6px; color: #9fd3ff; min-height: 1em; }
#tools { position: absolute; left: 0; right: 0; bottom: 12px; margin: 0 auto; width: fit-content; display: flex; gap: 3px; padding: 5px; flex-wrap: wrap; justify-content: center; max-width: calc(100% - 24px); }
#hud button { font: inherit; color: inherit; background: #2b3036; border: 1px solid #444b53; border-radius: 6px; padding: 5px 8px; cursor: pointer; min-width: 44px; min-height: 36px; touch-action: manipulation; }
#hud button:hover { background: #353b42; }
#hud button[aria-pressed="true"] { background: #7a2230; border-color: #c0485a; }
#hud button.primary { background: #2f6b45; border-color: #4c9a68; }
#hud kbd { margin-left: 5px; font: 11px ui-monospace, monospace; color: #a9a39d; border: 1px solid #555; border-radius: 3px; padding: 0 3px; }
#tools .sep { width: 1px; background: #444b53; margin: 2px 4px; }
#hud .card { width: min(360px, calc(100vw - 60px)); padding: 14px 18px; overflow: auto; }
#hud .card h2 { margin: 0 0 8px; font-size: 20px; }
#hud .card .small { color: #a9a39d; font-size: 13px; }
#hud .card dl { display: grid; grid-template-columns: auto 1fr; gap: 4px 16px; margin: 12px 0; }
#hud .card dt { color: #a9a39d; }
#hud .card dd { margin: 0; font-weight: 600; font-variant-numeric: tabular-nums; }
#hud .card .row { display: flex; gap: 8px; justify-content: flex-end; flex-wrap: wrap; }
#hud [hidden] { display: none !important; }
@media (max-width: 640px) {
  #hud-column { top: var(--hud-top, 64px); }
  #measures { width: 200px; padding: 6px 8px; font-size: 12px; }
  #measures .value { font-size: 15px; }
  #hud button { padding: 4px 6px; }
}
`;
