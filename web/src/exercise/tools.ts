// The trainee's tools: what each does, its key, and how the pointer uses it.
//   view     drag turns the camera, a click cuts (the demo as it always was)
//   cut      a click cuts; a drag draws the incision, its length sets the rate
//   suction  held: removes blood within the tip at a set mL/s
//   gauze    held: blots a wider area, up to the gauze's capacity
//   pressure held on a bleeding point: slows it while held
//   clip     a click on a bleeding point stops it for good
//   cautery  a click on a bleeding point burns it shut (a burn mark stays)
// With any tool but "view", the right button (or two fingers) turns the camera.

export type ToolName = "view" | "cut" | "suction" | "gauze" | "pressure" | "clip" | "cautery";

export interface ToolInfo {
  name: ToolName;
  label: string;
  /** The keyboard shortcut (lower case). */
  key: string;
  /** "click": acts on release; "drag": acts on release with the drag's length; "hold": acts every frame while pressed. */
  use: "click" | "drag" | "hold";
  /** Acts on a bleeding point (nearest wound under the tip), not on any tissue. */
  onSource: boolean;
  /** What the hint line says while it is picked. */
  hint: string;
  /** Cursor ring colour. */
  color: number;
}

export const TOOLS: readonly ToolInfo[] = [
  {
    name: "view",
    label: "view",
    key: "v",
    use: "click",
    onSource: false,
    hint: "click the organ to make a cut",
    color: 0xffffff,
  },
  {
    name: "cut",
    label: "cut",
    key: "c",
    use: "drag",
    onSource: false,
    hint: "click to cut, or drag: a longer cut bleeds more",
    color: 0xffe0a0,
  },
  {
    name: "suction",
    label: "suction",
    key: "s",
    use: "hold",
    onSource: false,
    hint: "hold over the blood to suck it up",
    color: 0x80d0ff,
  },
  {
    name: "gauze",
    label: "gauze",
    key: "g",
    use: "hold",
    onSource: false,
    hint: "press and hold to blot a wide area",
    color: 0xf4f4f0,
  },
  {
    name: "pressure",
    label: "pressure",
    key: "p",
    use: "hold",
    onSource: true,
    hint: "hold on a bleeding point to slow it",
    color: 0xb0ffb0,
  },
  {
    name: "clip",
    label: "clip",
    key: "k",
    use: "click",
    onSource: true,
    hint: "click a bleeding point to clip it",
    color: 0xd0d8e0,
  },
  {
    name: "cautery",
    label: "cautery",
    key: "b",
    use: "click",
    onSource: true,
    hint: "click a bleeding point to burn it shut",
    color: 0xffa040,
  },
];

export function toolInfo(name: ToolName): ToolInfo {
  return TOOLS.find((t) => t.name === name) ?? TOOLS[0];
}

/** The tool a key picks, or null. */
export function toolForKey(key: string): ToolName | null {
  return TOOLS.find((t) => t.key === key.toLowerCase())?.name ?? null;
}
