// The pointer (mouse, pen or one finger: pointer events) with the tool picked. A press
// and release that moves less than CLICK_SLOP is a click; a drag with the cut tool is an
// incision; suction, gauze and pressure act while held. A second finger hands the gesture
// to the camera (pinch, turn). With the view tool the left button turns the camera as
// before and a click cuts; with any other tool the right button turns it.
import { MOUSE, TOUCH, type Vector3 } from "three";
import type { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import type { Vec3 } from "../core/types.js";
import { CLICK_SLOP } from "../stage/clicks.js";
import type { Exercise, Wound } from "./Exercise.js";
import { toolInfo, type ToolName } from "./tools.js";

export interface SurfaceHit {
  world: Vector3;
  local: Vector3;
  normal: Vector3;
}

export interface ToolPointerHost {
  tool(): ToolName;
  exercise(): Exercise | null;
  pick(clientX: number, clientY: number): SurfaceHit | null;
  /** A cut at `at` (the model's frame) of `lengthMm` (undefined: a click). */
  cut(at: Vec3, lengthMm?: number): void;
  /** Clip or cautery closed `wound`. */
  closed(wound: Wound, tool: "clip" | "cautery"): void;
  /** The tool's reach, meters (the cursor ring). */
  reach(tool: ToolName): number;
  /** A short line for the trainee ("no bleeding point under the tip"). */
  say(text: string): void;
  /** The pointer moved over the canvas (null: off the organ). */
  hover(hit: SurfaceHit | null, active: boolean): void;
}

interface Press {
  id: number;
  x: number;
  y: number;
  hit: SurfaceHit | null;
  moved: boolean;
}

const toVec = (v: Vector3): Vec3 => [v.x, v.y, v.z];

export class ToolPointer {
  private readonly target: HTMLElement;
  private readonly host: ToolPointerHost;
  private press: Press | null = null;
  private readonly pointers = new Set<number>();
  private readonly listeners: [string, (e: PointerEvent) => void][];

  constructor(target: HTMLElement, host: ToolPointerHost) {
    this.target = target;
    this.host = host;
    this.listeners = [
      ["pointerdown", (e) => this.down(e)],
      ["pointermove", (e) => this.move(e)],
      ["pointerup", (e) => this.up(e)],
      ["pointercancel", (e) => this.cancel(e)],
      ["pointerleave", () => this.host.hover(null, false)],
    ];
    for (const [type, fn] of this.listeners) target.addEventListener(type, fn as EventListener);
    target.addEventListener("contextmenu", preventDefault);
  }

  /** Gives the left button / one finger to the tool, or (view tool) to the camera. */
  configure(controls: OrbitControls | null, tool: ToolName): void {
    this.end();
    this.target.style.cursor = tool === "view" ? "" : "crosshair";
    if (!controls) return;
    if (tool === "view") {
      controls.mouseButtons = { LEFT: MOUSE.ROTATE, MIDDLE: MOUSE.DOLLY, RIGHT: MOUSE.PAN };
      controls.touches = { ONE: TOUCH.ROTATE, TWO: TOUCH.DOLLY_PAN };
    } else {
      controls.mouseButtons = { LEFT: null, MIDDLE: MOUSE.DOLLY, RIGHT: MOUSE.ROTATE };
      controls.touches = { ONE: null, TWO: TOUCH.DOLLY_ROTATE };
    }
  }

  /** Lets go of whatever is held (the tool changed, the exercise ended). */
  end(): void {
    if (this.press) this.finishHold();
    this.press = null;
  }

  dispose(): void {
    this.end();
    for (const [type, fn] of this.listeners) this.target.removeEventListener(type, fn as EventListener);
    this.target.removeEventListener("contextmenu", preventDefault);
  }

  private down(e: PointerEvent): void {
    this.pointers.add(e.pointerId);
    if (this.pointers.size > 1) {
      // A second finger: the gesture is the camera's.
      this.end();
      return;
    }
    if (e.button !== 0) return;
    const hit = this.host.pick(e.clientX, e.clientY);
    this.press = { id: e.pointerId, x: e.clientX, y: e.clientY, hit, moved: false };
    const tool = this.host.tool();
    if (toolInfo(tool).use === "hold") this.startHold(tool, hit);
    this.host.hover(hit, true);
  }

  private move(e: PointerEvent): void {
    const hit = this.host.pick(e.clientX, e.clientY);
    const p = this.press;
    if (p && p.id === e.pointerId) {
      if (Math.hypot(e.clientX - p.x, e.clientY - p.y) >= CLICK_SLOP) p.moved = true;
      const ex = this.host.exercise();
      if (ex && (this.host.tool() === "suction" || this.host.tool() === "gauze"))
        ex.moveHeld(hit ? toVec(hit.local) : null);
    }
    this.host.hover(hit, p !== null);
  }

  private up(e: PointerEvent): void {
    this.pointers.delete(e.pointerId);
    const p = this.press;
    if (!p || p.id !== e.pointerId) return;
    this.press = null;
    const tool = this.host.tool();
    const info = toolInfo(tool);
    if (info.use === "hold") {
      this.finishHold();
    } else if (tool === "cut" && p.moved) {
      const end = this.host.pick(e.clientX, e.clientY);
      if (p.hit && end) this.host.cut(toVec(p.hit.local), p.hit.local.distanceTo(end.local) * 1000);
    } else if (!p.moved && p.hit) {
      this.click(tool, p.hit);
    }
    this.host.hover(this.host.pick(e.clientX, e.clientY), false);
  }

  private cancel(e: PointerEvent): void {
    this.pointers.delete(e.pointerId);
    if (this.press?.id === e.pointerId) this.end();
  }

  private click(tool: ToolName, hit: SurfaceHit): void {
    if (tool === "view" || tool === "cut") {
      this.host.cut(toVec(hit.local));
      return;
    }
    const ex = this.host.exercise();
    if (!ex || ex.finished || (tool !== "clip" && tool !== "cautery")) return;
    const wound = ex.woundNear(toVec(hit.local), this.host.reach(tool));
    if (!wound) return this.host.say(`no bleeding point under the ${tool === "clip" ? "clip" : "cautery tip"}`);
    ex.close(wound, tool);
    this.host.closed(wound, tool);
  }

  private startHold(tool: ToolName, hit: SurfaceHit | null): void {
    const ex = this.host.exercise();
    if (!ex || ex.finished) return;
    if (tool === "suction" || tool === "gauze") {
      ex.hold(tool, hit ? toVec(hit.local) : null);
    } else if (tool === "pressure") {
      const wound = hit ? ex.woundNear(toVec(hit.local), this.host.reach(tool)) : null;
      if (wound) ex.press(wound);
      else this.host.say("press on a bleeding point");
    }
  }

  private finishHold(): void {
    const ex = this.host.exercise();
    if (!ex) return;
    ex.lift();
    ex.release();
  }
}

function preventDefault(e: Event): void {
  e.preventDefault();
}
