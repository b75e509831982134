// Controls: the player clock, buttons, scrubber, keyboard shortcuts and the
// mouse camera. Everything goes through the viewer's own functions, so the
// page's state stays the single source of truth.

// Time-based playback: the frame shown is where the clock is at B's frame
// rate times the speed, whatever rate the screen refreshes at.
export class Player {
  constructor(fps, frames, onFrame) {
    this.fps = fps;
    this.frames = frames;
    this.onFrame = onFrame;
    this.playing = false;
    this.speed = 1;
    this.request = 0;
  }

  play(frame) {
    if (this.playing) return;
    this.playing = true;
    this.startFrame = frame >= this.frames - 1 ? 0 : frame;
    this.startTime = performance.now();
    const tick = (now) => {
      if (!this.playing) return;
      const elapsed = Math.max(0, now - this.startTime) / 1000;
      const f = (this.startFrame + Math.floor(elapsed * this.fps * this.speed)) % this.frames;
      this.onFrame(f);
      this.request = requestAnimationFrame(tick);
    };
    this.request = requestAnimationFrame(tick);
  }

  pause() {
    this.playing = false;
    cancelAnimationFrame(this.request);
  }

  // Keeps the shown frame when the speed changes mid-play.
  setSpeed(speed, frame) {
    this.speed = speed;
    if (this.playing) {
      this.startFrame = frame;
      this.startTime = performance.now();
    }
  }
}

const SPEEDS = [0.1, 0.25, 0.5, 1, 2, 4];

export function bindControls(viewer, elements) {
  const { canvas, scrubber, speed, buttons } = elements;
  const state = viewer.state;
  buttons.play.addEventListener("click", () => viewer.togglePlay());
  buttons.first.addEventListener("click", () => viewer.setFrame(0));
  buttons.last.addEventListener("click", () => viewer.setFrame(state.frameCount - 1));
  buttons.prev.addEventListener("click", () => viewer.step(-1));
  buttons.next.addEventListener("click", () => viewer.step(1));
  buttons.layout.addEventListener("click", () => viewer.setLayout(state.layout === "side" ? "overlay" : "side"));
  buttons.labels.addEventListener("click", () => viewer.toggleLabels());
  buttons.camera.addEventListener("click", () => viewer.resetCamera());
  buttons.help.addEventListener("click", () => viewer.toggleHelp());
  for (const b of buttons.warps) b.addEventListener("click", () => viewer.setWarp(b.dataset.warp));
  // A button clicked with the mouse gives the focus back, so Space keeps
  // meaning play / pause instead of clicking that button again.
  for (const b of document.querySelectorAll("button")) {
    b.addEventListener("click", (event) => { if (event.detail > 0) b.blur(); });
  }
  scrubber.addEventListener("input", () => viewer.setFrame(Number(scrubber.value)));
  speed.addEventListener("change", () => viewer.setSpeed(Number(speed.value)));

  window.addEventListener("keydown", (event) => {
    if (event.target instanceof HTMLSelectElement || event.ctrlKey || event.metaKey || event.altKey) return;
    // The focused scrubber moves itself with these keys (and reports it as input).
    if (event.target instanceof HTMLInputElement &&
        ["ArrowLeft", "ArrowRight", "ArrowUp", "ArrowDown", "Home", "End", "PageUp", "PageDown"].includes(event.key)) return;
    const big = event.shiftKey ? 10 : 1;
    const speedIndex = SPEEDS.indexOf(state.speed);
    switch (event.key) {
      case " ": viewer.togglePlay(); break;
      case "ArrowRight": viewer.step(big); break;
      case "ArrowLeft": viewer.step(-big); break;
      case "Home": viewer.setFrame(0); break;
      case "End": viewer.setFrame(state.frameCount - 1); break;
      case "]": case "+": viewer.setSpeed(SPEEDS[Math.min(SPEEDS.length - 1, speedIndex + 1)]); break;
      case "[": case "-": viewer.setSpeed(SPEEDS[Math.max(0, speedIndex - 1)]); break;
      case "1": viewer.setWarp("dtw"); break;
      case "2": viewer.setWarp("utw"); break;
      case "3": viewer.setWarp("none"); break;
      case "o": case "O": viewer.setLayout(state.layout === "side" ? "overlay" : "side"); break;
      case "l": case "L": viewer.toggleLabels(); break;
      case "r": case "R": viewer.resetCamera(); break;
      case "?": viewer.toggleHelp(); break;
      default: return;
    }
    event.preventDefault();
  });

  // Mouse: drag orbits, Shift+drag or the right button pans, the wheel zooms.
  let drag = null;
  canvas.addEventListener("contextmenu", (event) => event.preventDefault());
  canvas.addEventListener("pointerdown", (event) => {
    drag = { x: event.clientX, y: event.clientY, pan: event.button === 2 || event.shiftKey || event.button === 1 };
    canvas.setPointerCapture(event.pointerId);
    canvas.classList.add("dragging");
  });
  canvas.addEventListener("pointermove", (event) => {
    if (!drag) return;
    const dx = event.clientX - drag.x, dy = event.clientY - drag.y;
    drag.x = event.clientX;
    drag.y = event.clientY;
    if (drag.pan) viewer.camera.pan(dx, dy, canvas.clientHeight);
    else viewer.camera.orbit(dx, dy);
    viewer.render();
  });
  const end = () => { drag = null; canvas.classList.remove("dragging"); };
  canvas.addEventListener("pointerup", end);
  canvas.addEventListener("pointercancel", end);
  canvas.addEventListener("wheel", (event) => {
    event.preventDefault();
    viewer.camera.zoom(Math.exp(event.deltaY * 0.0012));
    viewer.render();
  }, { passive: false });

  // Clicking a plot seeks B's frame there.
  elements.curves.addEventListener("pointerdown", (event) => {
    const r = elements.curves.getBoundingClientRect();
    viewer.setFrame(viewer.curvePlot.frameAt(event.clientX - r.left, state.frameCount));
  });
  elements.cost.addEventListener("pointerdown", (event) => {
    const r = elements.cost.getBoundingClientRect();
    const f = viewer.costPlot.frameAt(event.clientX - r.left, event.clientY - r.top);
    if (f !== null) viewer.setFrame(f);
  });
  window.addEventListener("resize", () => viewer.render(true));
}
