// Frames per second, measured over half-second windows (steadier than one frame's dt).
export class FrameRate {
  fps = 0;
  private frames = 0;
  private time = 0;

  /** Counts one frame that took `dt` seconds. */
  tick(dt: number): void {
    this.frames++;
    this.time += dt;
    if (this.time < 0.5) return;
    this.fps = this.frames / this.time;
    this.frames = 0;
    this.time = 0;
  }
}
