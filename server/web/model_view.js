// The 3D view: the opened mesh, its faces coloured by piece or by strain, its seams drawn by reason,
// turned with the pointer (drag), the wheel or the keyboard (arrows, + and -). three.js, drawn on
// demand rather than in an animation loop.
import * as THREE from "./vendor/three.module.min.js";
import { REASON_COLOURS, pieceColour, strainColour } from "./result_model.js";

const HIGHLIGHT = new THREE.Color("#ffe066");

export class ModelView {
  /**
   * @param {HTMLCanvasElement} canvas
   * @param {{onHover?: (piece: number|null) => void}} [options]
   */
  constructor(canvas, { onHover } = {}) {
    this.canvas = canvas;
    this.onHover = onHover;
    // preserveDrawingBuffer: the picture stays readable after it is shown (screenshots, tests).
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color("#f4f4f4");
    this.camera = new THREE.PerspectiveCamera(35, 1, 0.01, 1000);
    this.scene.add(new THREE.AmbientLight(0xffffff, 1.2));
    this.light = new THREE.DirectionalLight(0xffffff, 1.8);
    this.camera.add(this.light);
    this.scene.add(this.camera);
    this.orbit = { azimuth: 0.6, elevation: 0.3, distance: 3, target: new THREE.Vector3() };
    this.raycaster = new THREE.Raycaster();
    this.highlighted = null;
    this.#listen();
    new ResizeObserver(() => this.#resize()).observe(canvas);
  }

  /**
   * Shows a result. `positions` x, y, z per pattern vertex; `faces` [a, b, c] per face; `facePiece` the
   * piece of each face; `faceStrain` each face's largest strain; `seams` [{reason, points}].
   */
  show({ positions, faces, facePiece, faceStrain, maxStrain, seams }) {
    this.#clear();
    this.facePiece = facePiece;
    this.faceStrain = faceStrain;
    this.maxStrain = maxStrain;
    const corners = new Float32Array(faces.length * 9);
    faces.forEach((face, f) => {
      face.forEach((v, c) => corners.set(positions.subarray(3 * v, 3 * v + 3), 9 * f + 3 * c));
    });
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute("position", new THREE.BufferAttribute(corners, 3));
    geometry.setAttribute("color", new THREE.BufferAttribute(new Float32Array(corners.length), 3));
    geometry.computeVertexNormals();  // unindexed: one normal per face, flat shading
    geometry.computeBoundingSphere();
    const material = new THREE.MeshLambertMaterial({
      vertexColors: true,
      side: THREE.DoubleSide,
      polygonOffset: true,  // the seams, drawn at the surface, stay in front of it
      polygonOffsetFactor: 1,
      polygonOffsetUnits: 1,
    });
    this.mesh = new THREE.Mesh(geometry, material);
    this.scene.add(this.mesh);

    for (const [reason, colour] of Object.entries(REASON_COLOURS)) {
      const segments = [];
      for (const seam of seams) {
        if (seam.reason !== reason) continue;
        for (let i = 0; i + 1 < seam.points.length; ++i) segments.push(...seam.points[i], ...seam.points[i + 1]);
      }
      if (!segments.length) continue;
      const lines = new THREE.BufferGeometry();
      lines.setAttribute("position", new THREE.BufferAttribute(Float32Array.from(segments), 3));
      this.scene.add(new THREE.LineSegments(lines, new THREE.LineBasicMaterial({ color: colour })));
    }
    const sphere = geometry.boundingSphere;
    this.orbit.target.copy(sphere.center);
    this.orbit.distance = sphere.radius * 3.2;
    this.camera.near = sphere.radius / 100;
    this.camera.far = sphere.radius * 100;
    this.colourBy("piece");
  }

  /** "piece" (a colour per piece) or "strain" (each face by its largest strain against the bound). */
  colourBy(mode) {
    this.mode = mode;
    this.#paint();
  }

  /** Lights up one piece (null for none). */
  highlight(piece) {
    if (piece === this.highlighted) return;
    this.highlighted = piece;
    this.#paint();
  }

  #paint() {
    if (!this.mesh) return;
    const colours = this.mesh.geometry.getAttribute("color");
    const pieceColours = new Map();
    const colour = new THREE.Color();
    for (let f = 0; f < this.facePiece.length; ++f) {
      const piece = this.facePiece[f];
      if (piece === this.highlighted) {
        colour.copy(HIGHLIGHT);
      } else if (this.mode === "strain") {
        colour.setRGB(...strainColour(this.faceStrain[f] ?? 0, this.maxStrain));
      } else {
        if (!pieceColours.has(piece)) pieceColours.set(piece, new THREE.Color(pieceColour(piece)));
        colour.copy(pieceColours.get(piece));
      }
      for (let c = 0; c < 3; ++c) colours.setXYZ(3 * f + c, colour.r, colour.g, colour.b);
    }
    colours.needsUpdate = true;
    this.render();
  }

  render() {
    const { azimuth, elevation, distance, target } = this.orbit;
    this.camera.position.set(
      target.x + distance * Math.cos(elevation) * Math.sin(azimuth),
      target.y + distance * Math.sin(elevation),
      target.z + distance * Math.cos(elevation) * Math.cos(azimuth));
    this.camera.lookAt(target);
    this.light.position.set(1, 2, 3);
    this.renderer.render(this.scene, this.camera);
  }

  #clear() {
    for (const child of [...this.scene.children]) {
      if (child === this.camera) continue;
      child.geometry?.dispose();
      child.material?.dispose();
      this.scene.remove(child);
    }
    this.mesh = null;
    this.highlighted = null;
  }

  #resize() {
    const { clientWidth: width, clientHeight: height } = this.canvas;
    if (!width || !height) return;
    this.renderer.setSize(width, height, false);
    this.camera.aspect = width / height;
    this.camera.updateProjectionMatrix();
    this.render();
  }

  #turn(dAzimuth, dElevation) {
    this.orbit.azimuth -= dAzimuth;
    this.orbit.elevation = Math.max(-1.5, Math.min(1.5, this.orbit.elevation + dElevation));
    this.render();
  }

  #zoom(factor) {
    this.orbit.distance *= factor;
    this.render();
  }

  #pieceAt(event) {
    if (!this.mesh) return null;
    const box = this.canvas.getBoundingClientRect();
    const pointer = new THREE.Vector2(((event.clientX - box.left) / box.width) * 2 - 1, -((event.clientY - box.top) / box.height) * 2 + 1);
    this.raycaster.setFromCamera(pointer, this.camera);
    const hit = this.raycaster.intersectObject(this.mesh)[0];
    return hit ? this.facePiece[hit.faceIndex] : null;
  }

  #listen() {
    let drag = null;
    let pending = null;
    this.canvas.addEventListener("pointerdown", (event) => {
      drag = { x: event.clientX, y: event.clientY };
      this.canvas.setPointerCapture(event.pointerId);
    });
    this.canvas.addEventListener("pointerup", () => (drag = null));
    this.canvas.addEventListener("pointermove", (event) => {
      if (drag) {
        this.#turn(((event.clientX - drag.x) / this.canvas.clientWidth) * 4, ((event.clientY - drag.y) / this.canvas.clientHeight) * 3);
        drag = { x: event.clientX, y: event.clientY };
        return;
      }
      // One pick per frame: a ray cast over a large mesh takes milliseconds.
      if (pending) return;
      pending = requestAnimationFrame(() => {
        pending = null;
        this.onHover?.(this.#pieceAt(event));
      });
    });
    this.canvas.addEventListener("pointerleave", () => this.onHover?.(null));
    this.canvas.addEventListener("wheel", (event) => {
      event.preventDefault();
      this.#zoom(Math.exp(event.deltaY * 0.001));
    }, { passive: false });
    this.canvas.addEventListener("keydown", (event) => {
      const step = 0.1;
      const keys = {
        ArrowLeft: () => this.#turn(-step, 0),
        ArrowRight: () => this.#turn(step, 0),
        ArrowUp: () => this.#turn(0, step),
        ArrowDown: () => this.#turn(0, -step),
        "+": () => this.#zoom(0.9),
        "=": () => this.#zoom(0.9),
        "-": () => this.#zoom(1.1),
      };
      if (keys[event.key]) {
        event.preventDefault();
        keys[event.key]();
      }
    });
  }
}
