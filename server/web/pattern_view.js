// The 2D view: the pattern's pieces as SVG paths at their laid-out places, panned by dragging, zoomed
// with the wheel or the keyboard (+, -, arrows, 0 to fit), a piece lit up on hover.
import { pieceColour } from "./result_model.js";

const SVG = "http://www.w3.org/2000/svg";

export class PatternView {
  /**
   * @param {SVGSVGElement} svg
   * @param {{onHover?: (piece: number|null) => void}} [options]
   */
  constructor(svg, { onHover } = {}) {
    this.svg = svg;
    this.onHover = onHover;
    this.paths = [];
    this.#listen();
  }

  /** Draws the pieces: `outlines[piece]` loops of pattern vertex indices into `vertices` [[u, v], ...]. */
  show(vertices, outlines) {
    this.svg.replaceChildren();
    // The pattern's v axis points up, the SVG's y down: the group mirrors it.
    const group = document.createElementNS(SVG, "g");
    group.setAttribute("transform", "scale(1 -1)");
    let [minX, minY, maxX, maxY] = [Infinity, Infinity, -Infinity, -Infinity];
    this.paths = outlines.map((loops, piece) => {
      const path = document.createElementNS(SVG, "path");
      path.setAttribute("d", loops.map((loop) => "M" + loop.map((v) => `${vertices[v][0]} ${vertices[v][1]}`).join("L") + "Z").join(""));
      path.setAttribute("fill", pieceColour(piece));
      path.setAttribute("fill-rule", "evenodd");
      path.setAttribute("class", "piece");
      path.dataset.piece = String(piece);
      const title = document.createElementNS(SVG, "title");
      title.textContent = `P${piece + 1}`;
      path.append(title);
      group.append(path);
      for (const loop of loops) {
        for (const v of loop) {
          minX = Math.min(minX, vertices[v][0]);
          maxX = Math.max(maxX, vertices[v][0]);
          minY = Math.min(minY, -vertices[v][1]);
          maxY = Math.max(maxY, -vertices[v][1]);
        }
      }
      return path;
    });
    this.svg.append(group);
    const margin = 0.03 * Math.max(maxX - minX, maxY - minY, 1e-9);
    this.extent = { x: minX - margin, y: minY - margin, width: maxX - minX + 2 * margin, height: maxY - minY + 2 * margin };
    this.fit();
  }

  /** The whole pattern in view. */
  fit() {
    if (!this.extent) return;
    this.view = { ...this.extent };
    this.#apply();
  }

  /** Lights up one piece (null for none). */
  highlight(piece) {
    this.paths.forEach((path, index) => path.classList.toggle("highlighted", index === piece));
  }

  /** Zooms by `factor` (under 1 closer) about a point of the view in SVG units (its centre if none). */
  zoom(factor, about) {
    if (!this.view) return;
    const centre = about ?? { x: this.view.x + this.view.width / 2, y: this.view.y + this.view.height / 2 };
    this.view = {
      x: centre.x - (centre.x - this.view.x) * factor,
      y: centre.y - (centre.y - this.view.y) * factor,
      width: this.view.width * factor,
      height: this.view.height * factor,
    };
    this.#apply();
  }

  /** Moves the view by a share of its size. */
  pan(dx, dy) {
    if (!this.view) return;
    this.view.x += dx * this.view.width;
    this.view.y += dy * this.view.height;
    this.#apply();
  }

  #apply() {
    const { x, y, width, height } = this.view;
    this.svg.setAttribute("viewBox", `${x} ${y} ${width} ${height}`);
  }

  // The point under a pointer event, in SVG units.
  #pointAt(event) {
    const box = this.svg.getBoundingClientRect();
    const scale = Math.max(this.view.width / box.width, this.view.height / box.height);
    // preserveAspectRatio xMidYMid meet: the view is centred in the box at the larger scale.
    const offsetX = (box.width * scale - this.view.width) / 2;
    const offsetY = (box.height * scale - this.view.height) / 2;
    return { x: this.view.x - offsetX + (event.clientX - box.left) * scale, y: this.view.y - offsetY + (event.clientY - box.top) * scale };
  }

  #listen() {
    let drag = null;
    this.svg.addEventListener("pointerdown", (event) => {
      if (!this.view) return;
      drag = this.#pointAt(event);
      this.svg.setPointerCapture(event.pointerId);
    });
    this.svg.addEventListener("pointerup", () => (drag = null));
    this.svg.addEventListener("pointermove", (event) => {
      if (drag) {
        const at = this.#pointAt(event);
        this.view.x -= at.x - drag.x;
        this.view.y -= at.y - drag.y;
        this.#apply();
        return;
      }
      const piece = event.target.dataset?.piece;
      this.onHover?.(piece === undefined ? null : Number(piece));
    });
    this.svg.addEventListener("pointerleave", () => this.onHover?.(null));
    this.svg.addEventListener("wheel", (event) => {
      if (!this.view) return;
      event.preventDefault();
      this.zoom(Math.exp(event.deltaY * 0.001), this.#pointAt(event));
    }, { passive: false });
    this.svg.addEventListener("keydown", (event) => {
      const keys = {
        "+": () => this.zoom(0.8),
        "=": () => this.zoom(0.8),
        "-": () => this.zoom(1.25),
        "0": () => this.fit(),
        ArrowLeft: () => this.pan(-0.1, 0),
        ArrowRight: () => this.pan(0.1, 0),
        ArrowUp: () => this.pan(0, -0.1),
        ArrowDown: () => this.pan(0, 0.1),
      };
      if (keys[event.key]) {
        event.preventDefault();
        keys[event.key]();
      }
    });
  }
}
