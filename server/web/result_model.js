// What the viewer draws, computed from a job's two results: the JSON document (pattern, seams,
// metrics, per-piece figures) and the OBJ (the opened mesh's 3D positions, in the order of the
// document's pattern.vertices). Plain functions without the DOM, so that Node can test them too.

/** Seam colours by the reason the result gives (seams.paths[k].reason). */
export const REASON_COLOURS = Object.freeze({
  strain: "#d62728",
  curvature: "#ff7f0e",
  closed_seed: "#9467bd",
  loop_join: "#17becf",
  handle: "#8c564b",
  flip: "#e377c2",
  overlap: "#bcbd22",
  user: "#1f77b4",
  file: "#2ca02c",
  unknown: "#7f7f7f",
});

/** A colour per piece: hues spread by the golden angle, light enough for the seams to show on them. */
export function pieceColour(piece) {
  const hue = (piece * 137.508) % 360;
  return `hsl(${hue.toFixed(1)}, 55%, 72%)`;
}

/**
 * The `v` lines of an OBJ as a Float32Array (x, y, z per vertex). Throws, naming the line, on a `v`
 * line without three numbers.
 */
export function objPositions(text) {
  const values = [];
  let line = 0;
  for (const row of text.split("\n")) {
    ++line;
    if (!row.startsWith("v ")) continue;
    const parts = row.trim().split(/\s+/);
    const xyz = parts.slice(1, 4).map(Number);
    if (xyz.length !== 3 || xyz.some((c) => !Number.isFinite(c))) throw new Error(`the OBJ result's line ${line} is not a vertex: ${row}`);
    values.push(...xyz);
  }
  return Float32Array.from(values);
}

/**
 * Each piece's outline loops in the pattern, as arrays of pattern vertex indices: the edges that one
 * face only uses, chained head to tail in the faces' own direction (the outer loop and any holes; an
 * even-odd fill draws the holes).
 */
export function pieceOutlines(pattern) {
  const pieces = pattern.pieces.length;
  const edgeUses = new Map();  // "a b" with a < b -> number of faces using it
  const key = (a, b) => (a < b ? `${a} ${b}` : `${b} ${a}`);
  for (const [a, b, c] of pattern.faces) {
    for (const [p, q] of [[a, b], [b, c], [c, a]]) edgeUses.set(key(p, q), (edgeUses.get(key(p, q)) ?? 0) + 1);
  }
  const next = Array.from({ length: pieces }, () => new Map());  // per piece: boundary vertex -> the next one
  pattern.faces.forEach(([a, b, c], face) => {
    for (const [p, q] of [[a, b], [b, c], [c, a]]) {
      if (edgeUses.get(key(p, q)) === 1) next[pattern.piece[face]].set(p, q);
    }
  });
  return next.map((links) => {
    const loops = [];
    const seen = new Set();
    for (const start of links.keys()) {
      if (seen.has(start)) continue;
      const loop = [];
      for (let v = start; v !== undefined && !seen.has(v); v = links.get(v)) {
        seen.add(v);
        loop.push(v);
      }
      if (loop.length >= 3) loops.push(loop);
    }
    return loops;
  });
}

/**
 * The seams as 3D polylines with their reason: each of seams.paths, its input vertex ids placed where
 * the pattern's copies of them are in the OBJ's positions.
 */
export function seamPolylines(document, positions) {
  const place = new Map();  // input vertex id -> its position
  document.pattern.source_vertex.forEach((source, v) => {
    if (!place.has(source)) place.set(source, [positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]]);
  });
  return document.seams.paths.map((path, index) => ({
    index,
    reason: path.reason in REASON_COLOURS ? path.reason : "unknown",
    points: path.vertices.filter((v) => place.has(v)).map((v) => place.get(v)),
  }));
}

/**
 * Per piece, what the viewer shows on hover: its name, face count, area, the strain figures against the
 * bound, and the sides of the seams that border it (from metrics.seam_sides).
 */
export function pieceFigures(document) {
  const pattern = document.pattern;
  const pieceOfSource = new Map();  // input vertex id -> pieces holding a copy of it
  pattern.source_vertex.forEach((source, v) => {
    if (!pieceOfSource.has(source)) pieceOfSource.set(source, new Set());
  });
  pattern.faces.forEach((face, f) => {
    for (const v of face) pieceOfSource.get(pattern.source_vertex[v]).add(pattern.piece[f]);
  });
  const seamsOfPiece = pattern.pieces.map(() => []);
  const sides = document.metrics.seam_sides ?? [];
  document.seams.paths.forEach((path, k) => {
    const touching = new Set();
    for (const v of path.vertices) for (const piece of pieceOfSource.get(v) ?? []) touching.add(piece);
    for (const piece of touching) if (sides[k]) seamsOfPiece[piece].push({ seam: k, reason: path.reason, ...sides[k] });
  });
  const flattened = document.flattening?.pieces ?? [];
  return pattern.pieces.map((piece, index) => ({
    name: `P${index + 1}`,
    faces: piece.faces,
    area: flattened[index]?.area,
    status: flattened[index]?.status,
    strain: flattened[index]?.strain,
    seams: seamsOfPiece[index],
  }));
}

/** A colour for a face's largest strain against the bound: blue (none) through white to red (over it). */
export function strainColour(strain, bound) {
  const t = Math.max(0, Math.min(1, Math.abs(strain) / (2 * bound)));
  if (t < 0.5) {
    const s = t / 0.5;
    return [0.2 + 0.8 * s, 0.4 + 0.6 * s, 1];
  }
  const s = (t - 0.5) / 0.5;
  return [1, 1 - 0.8 * s, 1 - 0.8 * s];
}

/** The result formats a job offers, with the file name each downloads as. */
export function resultFormats(document, id) {
  const formats = [
    ["json", "result document (JSON)", "json"],
    ["protobuf", "result document (protobuf)", "pb"],
    ["svg", "pattern (SVG)", "svg"],
    ["pdf", "pattern tiled for printing (PDF)", "pdf"],
    ["dxf", "pattern (DXF R12)", "dxf"],
    ["dxf-aama", "pattern (AAMA / ASTM D6673 DXF)", "aama.dxf"],
    ["obj", "opened mesh with its pattern as vt (OBJ)", "obj"],
  ];
  if (document.pattern.marker) formats.push(["marker-svg", "marker (SVG)", "marker.svg"], ["marker-dxf", "marker (DXF)", "marker.dxf"]);
  return formats.map(([format, label, extension]) => ({ format, label, file: `${id}.${extension}` }));
}
