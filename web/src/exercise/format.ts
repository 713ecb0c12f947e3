// Numbers as the trainee reads them.

/** "1:05" from seconds. */
export function clock(seconds: number): string {
  const s = Math.max(0, Math.floor(seconds));
  return `${Math.floor(s / 60)}:${String(s % 60).padStart(2, "0")}`;
}

/** mL to one decimal below 100, whole above. */
export function ml(value: number): string {
  return `${value < 100 ? value.toFixed(1) : value.toFixed(0)} mL`;
}

/** mL/min to one decimal below 10. */
export function mlPerMin(value: number): string {
  return `${value < 10 ? value.toFixed(1) : value.toFixed(0)} mL/min`;
}
