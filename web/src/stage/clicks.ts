// Click versus drag on a canvas that also orbits: a press and release of the primary
// button that moves less than CLICK_SLOP is a click (a cut); anything else belongs to the
// orbit controls. A second finger (a pinch) makes the gesture a zoom, not a click.

/** Pointer travel (CSS px) between down and up below which a press is a click, not a drag. */
export const CLICK_SLOP = 5;

/** Calls `onClick` with the client (CSS px) point of every click on `target`; returns a function that stops it. */
export function listenForClicks(target: HTMLElement, onClick: (clientX: number, clientY: number) => void): () => void {
  let down: { id: number; x: number; y: number } | null = null;
  const press = (e: PointerEvent) => {
    const second = down !== null && down.id !== e.pointerId;
    down = e.button === 0 && !second ? { id: e.pointerId, x: e.clientX, y: e.clientY } : null;
  };
  const release = (e: PointerEvent) => {
    const start = down;
    down = null;
    if (!start || start.id !== e.pointerId) return;
    if (Math.hypot(e.clientX - start.x, e.clientY - start.y) < CLICK_SLOP) onClick(e.clientX, e.clientY);
  };
  const cancel = () => (down = null);
  target.addEventListener("pointerdown", press);
  target.addEventListener("pointerup", release);
  target.addEventListener("pointercancel", cancel);
  return () => {
    target.removeEventListener("pointerdown", press);
    target.removeEventListener("pointerup", release);
    target.removeEventListener("pointercancel", cancel);
  };
}
