// The viewer's model code (server/web/result_model.js) on analytic patterns: outlines of a square, of a
// square with a hole and of two pieces; seams placed from the OBJ's positions; figures per piece.
import assert from "node:assert/strict";
import { test } from "node:test";

import { objPositions, pieceFigures, pieceOutlines, resultFormats, seamPolylines, strainColour } from "../../server/web/result_model.js";

// A unit square of two triangles, counter-clockwise.
const square = { faces: [[0, 1, 2], [0, 2, 3]], piece: [0, 0], pieces: [{ faces: 2 }], vertices: [[0, 0], [1, 0], [1, 1], [0, 1]] };

// A 3 x 3 grid of unit squares without the middle one: an outer loop of 12 edges, a hole of 4.
function frame() {
  const id = (i, j) => 4 * j + i;
  const faces = [];
  for (let j = 0; j < 3; ++j) {
    for (let i = 0; i < 3; ++i) {
      if (i === 1 && j === 1) continue;
      faces.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)], [id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
    }
  }
  return { faces, piece: faces.map(() => 0), pieces: [{ faces: faces.length }] };
}

test("a square's outline is its four corners in the faces' direction", () => {
  const [loops] = pieceOutlines(square);
  assert.equal(loops.length, 1);
  const loop = loops[0];
  const start = loop.indexOf(0);
  assert.deepEqual([...loop.slice(start), ...loop.slice(0, start)], [0, 1, 2, 3]);
});

test("a piece with a hole has two loops: 12 outer edges, 4 around the hole", () => {
  const [loops] = pieceOutlines(frame());
  assert.deepEqual(loops.map((loop) => loop.length).sort((a, b) => a - b), [4, 12]);
  const hole = loops.find((loop) => loop.length === 4);
  assert.deepEqual([...hole].sort((a, b) => a - b), [5, 6, 9, 10]);
});

test("each piece gets its own outlines", () => {
  const two = {
    faces: [[0, 1, 2], [3, 4, 5]],
    piece: [0, 1],
    pieces: [{ faces: 1 }, { faces: 1 }],
  };
  const outlines = pieceOutlines(two);
  assert.equal(outlines.length, 2);
  assert.deepEqual(outlines[1][0].sort(), [3, 4, 5]);
});

test("the OBJ's positions are read, and a broken vertex line is named", () => {
  assert.deepEqual([...objPositions("# x\nv 1 2 3\nvt 0 0\nv -1 0.5 2e1\nf 1 2 1\n")], [1, 2, 3, -1, 0.5, 20]);
  assert.throws(() => objPositions("v 1 2 3\nv 1 x 3\n"), /line 2/);
});

test("seams are placed at their input vertices' positions, through any copy of them", () => {
  // Input vertices 7, 8, 9; the pattern has vertex 7 twice (a seam split it).
  const document = {
    pattern: { source_vertex: [7, 8, 7, 9] },
    seams: { paths: [{ reason: "strain", vertices: [7, 8, 9] }, { reason: "something-new", vertices: [9, 7] }] },
  };
  const positions = Float32Array.from([0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1, 0]);
  const seams = seamPolylines(document, positions);
  assert.deepEqual(seams[0].points, [[0, 0, 0], [1, 0, 0], [0, 1, 0]]);
  assert.equal(seams[1].reason, "unknown");
});

test("a piece's figures list the seams that border it, with both sides", () => {
  const document = {
    pattern: { ...square, source_vertex: [0, 1, 2, 3] },
    seams: { paths: [{ reason: "strain", vertices: [0, 1] }, { reason: "flip", vertices: [10, 11] }] },
    metrics: { seam_sides: [{ left: 1, right: 1.01, difference: 0.01 }, { left: 2, right: 2, difference: 0 }] },
    flattening: { pieces: [{ area: 1, status: "converged", strain: { largest: 0.01 } }] },
  };
  const [figures] = pieceFigures(document);
  assert.equal(figures.name, "P1");
  assert.equal(figures.area, 1);
  assert.deepEqual(figures.seams, [{ seam: 0, reason: "strain", left: 1, right: 1.01, difference: 0.01 }]);
});

test("strain colours run from blue through white to red at twice the bound", () => {
  assert.deepEqual(strainColour(0, 0.05), [0.2, 0.4, 1]);
  assert.deepEqual(strainColour(0.05, 0.05), [1, 1, 1]);
  assert.deepEqual(strainColour(0.5, 0.05).map((c) => Math.round(c * 10) / 10), [1, 0.2, 0.2]);
});

test("the marker's files are offered only when the job nests", () => {
  const plain = resultFormats({ pattern: {} }, "J").map((f) => f.format);
  assert.ok(!plain.includes("marker-svg"));
  const nested = resultFormats({ pattern: { marker: {} } }, "J");
  assert.ok(nested.some((f) => f.format === "marker-dxf" && f.file === "J.marker.dxf"));
});
