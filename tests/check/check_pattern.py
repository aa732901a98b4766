#!/usr/bin/env python3
"""An independent check of a flatten job's result and pattern files.

Runs `flatcut flatten MESH` with the given options, writing the result document and the OBJ, SVG and DXF
patterns, then recomputes from the input mesh and the written files alone, sharing no code with flatcut:
  - every metric of the result (docs/result-format.md): area and edge-length distortion, the largest edge
    strain, flipped triangles, Sander's stretch (here from an SVD of each face's Jacobian, where flatcut
    uses the closed form), outline crossings and overlap share (exact polygon clipping by GEOS through
    shapely, where flatcut uses its own grid and clipping), per-face area ratio and strain, both sides of
    every seam, the seams' 3D length, each seam's notches on both sides at their arc lengths;
  - the pattern's structure: every piece a disk (V - E + F = 1, one boundary loop) as the result says,
    pieces laid out apart, every seam edge an edge of the input mesh and every path edge a seam edge;
  - the files: OBJ v and vt equal to the input positions and pattern.vertices, its faces and groups the
    pattern's; the SVG's and the DXF's outlines equal to each piece's boundary loops at true scale (the SVG
    flipped in y inside its 2 % margin), their seam lines the outline edges that lie on seams, a label per
    piece inside it; their cut
    lines around each piece's area between the seam allowance and twice it (GEOS's buffers, where flatcut
    offsets with Clipper; with hems and seams of allowances of their own, between the narrowest and
    twice the widest), no two pieces' cut lines overlapping, notch marks half their seam's allowance;
    the AAMA DXF's blocks, layers, lines, notches, grain lines and system text (check_aama).

usage: check_pattern.py FLATCUT MESH [FLATTEN_OPTION...]
Exits 1 listing every mismatch.
"""
import json
import math
import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ElementTree
from collections import defaultdict
import warnings
from pathlib import Path

import ezdxf
import numpy as np
from shapely.errors import ShapelyDeprecationWarning
from shapely.geometry import LineString, Point, Polygon
from shapely.ops import unary_union
from shapely.strtree import STRtree

# Metrics are doubles printed in full (17 digits): two computations of one sum agree to rounding.
METRIC_TOLERANCE = 1e-9
# The files print 9 significant digits.
FILE_DIGITS_TOLERANCE = 5e-9

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)


def close(reported, recomputed, what, tolerance=METRIC_TOLERANCE):
    if isinstance(reported, str) or isinstance(recomputed, str):
        check(reported == recomputed, f"{what}: result says {reported}, recomputed {recomputed}")
        return
    scale = max(1.0, abs(recomputed))
    check(abs(reported - recomputed) <= tolerance * scale, f"{what}: result says {reported!r}, recomputed {recomputed!r}")


def read_input_positions(path):
    """The vertex positions of an OBJ or ASCII OFF file, by their 0-based ids in file order."""
    text = Path(path).read_text(errors="replace")
    if path.suffix.lower() == ".obj":
        rows = [line.split()[1:4] for line in text.splitlines() if line.startswith("v ")]
        return np.array(rows, dtype=float)
    tokens = []
    for line in text.splitlines():
        tokens.extend(line.split("#", 1)[0].split())
    if tokens[0] != "OFF":
        raise SystemExit(f"{path}: only ASCII OFF is read here")
    vertex_count = int(tokens[1])
    return np.array(tokens[4:4 + 3 * vertex_count], dtype=float).reshape(vertex_count, 3)


def pairs_of_touching_boxes(geometries):
    """Index pairs i < j of the geometries whose bounding boxes meet, from an R-tree (shapely 1.8's
    query returns geometries, 2.0's their indices)."""
    with warnings.catch_warnings():  # Debian 12's shapely 1.8 warns that 2.0 changes STRtree's interface
        warnings.simplefilter("ignore", ShapelyDeprecationWarning)
        tree = STRtree(geometries)
    index_of = {id(g): k for k, g in enumerate(geometries)}
    for i, geometry in enumerate(geometries):
        for hit in tree.query(geometry):
            j = int(hit) if isinstance(hit, (int, np.integer)) else index_of[id(hit)]
            if j > i:
                yield i, j


def check_metrics(result, positions, uv, faces, piece):
    metrics = result["metrics"]
    p = positions[faces]  # (F, 3, 3)
    q = uv[faces]  # (F, 3, 2)
    area_3d = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    e1, e2 = q[:, 1] - q[:, 0], q[:, 2] - q[:, 0]
    signed_area_2d = 0.5 * (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])
    area_2d = np.abs(signed_area_2d)
    close(metrics["area_distortion"], np.abs(area_2d - area_3d).sum() / area_3d.sum(), "area_distortion")
    check(metrics["flipped_triangles"] == int((signed_area_2d <= 0).sum()),
          f"flipped_triangles: result says {metrics['flipped_triangles']}, recomputed {int((signed_area_2d <= 0).sum())}")
    ratio = np.where(area_3d > 0, area_2d / np.where(area_3d > 0, area_3d, 1), 0.0)
    worst = int(np.argmax(np.abs(np.array(metrics["face_area_ratio"]) - ratio)))
    close(metrics["face_area_ratio"][worst], ratio[worst], f"face_area_ratio[{worst}]")

    # Sander's stretch: J maps the pattern to the surface, J [e1 e2]_2D = [e1 e2]_3D; its singular values.
    if metrics["flipped_triangles"] == 0 or np.all(signed_area_2d != 0):
        edges_2d = np.stack([e1, e2], axis=2)  # (F, 2, 2), columns are edges
        edges_3d = np.stack([p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]], axis=2)  # (F, 3, 2)
        jacobian = edges_3d @ np.linalg.inv(edges_2d)
        singular = np.linalg.svd(jacobian, compute_uv=False)  # (F, 2), largest first
        l2 = math.sqrt(((singular ** 2).sum(axis=1) / 2 * area_3d).sum() / area_3d.sum())
        close(metrics["stretch_l2"], l2, "stretch_l2", 1e-8)
        close(metrics["stretch_linf"], singular[:, 0].max(), "stretch_linf", 1e-8)

    # Edges of the opened mesh: each undirected pair once; its strain also raises its faces' strain.
    directed = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    face_of = np.tile(np.arange(len(faces)), 3)
    undirected = np.sort(directed, axis=1)
    edges, edge_of = np.unique(undirected, axis=0, return_inverse=True)
    edge_of = edge_of.ravel()
    l3 = np.linalg.norm(positions[edges[:, 0]] - positions[edges[:, 1]], axis=1)
    l2 = np.linalg.norm(uv[edges[:, 0]] - uv[edges[:, 1]], axis=1)
    strain = np.where(l3 > 0, np.abs(l2 - l3) / np.where(l3 > 0, l3, 1), 0.0)
    close(metrics["edge_length_distortion"], np.abs(l2 - l3).sum() / l3.sum(), "edge_length_distortion")
    close(metrics["max_edge_strain"], strain.max(), "max_edge_strain")
    face_strain = np.zeros(len(faces))
    np.maximum.at(face_strain, face_of, strain[edge_of])
    worst = int(np.argmax(np.abs(np.array(metrics["face_max_strain"]) - face_strain)))
    close(metrics["face_max_strain"][worst], face_strain[worst], f"face_max_strain[{worst}]")

    # Outline edges: the undirected edges with one face. Crossings between two of one piece that share no
    # corner, by GEOS's robust predicate.
    uses = np.bincount(edge_of, minlength=len(edges))
    outline = [(int(a), int(b)) for a, b in edges[uses == 1]]
    outline_piece = {}
    for k in range(len(directed)):
        if uses[edge_of[k]] == 1:
            outline_piece[tuple(sorted(map(int, directed[k])))] = int(piece[face_of[k]])
    lines = [LineString([uv[a], uv[b]]) for a, b in outline]
    crossings = 0
    for i, j in pairs_of_touching_boxes(lines):
        if set(outline[i]) & set(outline[j]) or outline_piece[outline[i]] != outline_piece[outline[j]]:
            continue
        crossings += lines[i].crosses(lines[j])
    check(metrics["outline_crossings"] == crossings,
          f"outline_crossings: result says {metrics['outline_crossings']}, recomputed {crossings}")

    # Overlap share: area shared by faces of one piece with no common corner, over the pattern's area.
    triangles = [Polygon(t) for t in q]
    shared = 0.0
    for f, g in pairs_of_touching_boxes(triangles):
        if piece[f] == piece[g] and not set(faces[f]) & set(faces[g]):
            shared += triangles[f].intersection(triangles[g]).area
    close(metrics["overlap_share"], shared / area_2d.sum(), "overlap_share", 1e-7)
    return outline


def split_edges(result):
    """The input's non-manifold edges that the intake split into sheets, by input ids: a seam along one
    shares its ids with the edge of a face detached there."""
    return {frozenset(e) for r in result["input"]["repairs"] if r["kind"] == "split_nonmanifold_edges"
            for e in r.get("edges", [])}


def check_seams(result, input_positions, source, faces, uv):
    seams = result["seams"]
    input_edges = set()
    for f in faces:
        for k in range(3):
            input_edges.add(frozenset((int(source[f[k]]), int(source[f[(k + 1) % 3]]))))
    seam_edges = {frozenset(e) for e in seams["edges"]}
    check(len(seam_edges) == len(seams["edges"]), "seams.edges lists an edge twice")
    check(seam_edges <= input_edges, f"seams.edges not edges of the mesh: {list(seam_edges - input_edges)[:5]}")
    length = sum(np.linalg.norm(input_positions[a] - input_positions[b]) for a, b in seams["edges"])
    close(seams["length"], length, "seams.length")

    # Each directed pattern edge by its input ids: the face running a -> b is the seam's left side.
    sides_of = defaultdict(list)
    segments_of = defaultdict(list)
    for f in faces:
        for k in range(3):
            a, b = int(f[k]), int(f[(k + 1) % 3])
            sides_of[(int(source[a]), int(source[b]))].append(float(np.linalg.norm(uv[a] - uv[b])))
            segments_of[(int(source[a]), int(source[b]))].append((uv[a], uv[b]))
    sides = result["metrics"]["seam_sides"]
    check(len(sides) == len(seams["paths"]), f"{len(sides)} seam_sides for {len(seams['paths'])} seams")
    split = split_edges(result)
    path_edges = set()
    for n, (path, reported) in enumerate(zip(seams["paths"], sides)):
        left = right = 0.0
        for a, b in zip(path["vertices"], path["vertices"][1:]):
            path_edges.add(frozenset((a, b)))
            left += sum(sides_of[(a, b)])
            right += sum(sides_of[(b, a)])
        if any(frozenset(e) in split for e in zip(path["vertices"], path["vertices"][1:])):
            continue  # a face detached at a split edge has the seam's input ids too: not told apart here
        close(reported["left"], left, f"seam_sides[{n}].left")
        close(reported["right"], right, f"seam_sides[{n}].right")
        close(reported["difference"], abs(left - right), f"seam_sides[{n}].difference")
        # Sides further apart than a sewer takes (half a per cent) say why; sides within it do not.
        apart = reported["right"] > 0 and reported["difference"] > 0.005 * max(reported["left"], reported["right"])
        check(bool(reported.get("why")) == apart,
              f"seam_sides[{n}]: sides {reported['left']:.6g} and {reported['right']:.6g}, why {reported.get('why')!r}")
        check_notches(result, n, path["vertices"], segments_of, left, right)
    check(path_edges == seam_edges, "the seam paths' edges are not seams.edges")


def check_notches(result, n, vertices, segments_of, left, right):
    """The n-th seam's notches: on each side at 0, every notch_spacing up to the shorter side's length
    (widened to hold at most 1000), and the side's own end, each at that arc length along the side."""
    notches = result["pattern"]["notches"]
    check(len(notches) == len(result["seams"]["paths"]), f"{len(notches)} notch lists for {len(result['seams']['paths'])} seams")
    if n >= len(notches):
        return
    spacing = result["params"]["notch_spacing"]
    lengths = [length for length in (left, right) if length > 0]
    shorter = min(lengths) if lengths else 0.0
    shared = [0.0]
    if spacing > 0:
        step = max(spacing, shorter / 1000)
        shared += [k * step for k in range(1, int(math.ceil(shorter / step)) + 1) if k * step < shorter]
    for name, length in (("left", left), ("right", right)):
        side = notches[n][name]
        # The right side's faces run b -> a: its segments turned to run the seam's way.
        segments = [segment if name == "left" else segment[::-1] for a, b in zip(vertices, vertices[1:])
                    for segment in segments_of[(a, b) if name == "left" else (b, a)]]
        if not segments:
            check(not side["arc_lengths"], f"pattern.notches[{n}].{name}: notches on a side without faces")
            continue
        expected = shared + [length]
        check(len(side["arc_lengths"]) == len(expected) and np.allclose(side["arc_lengths"], expected, rtol=1e-9, atol=1e-12),
              f"pattern.notches[{n}].{name}: arc lengths {side['arc_lengths'][:4]}..., expected {expected[:4]}...")
        ends = np.cumsum([np.linalg.norm(b - a) for a, b in segments])
        for at, point in zip(expected, side["points"]):
            i = min(int(np.searchsorted(ends, at)), len(segments) - 1)
            a, b = segments[i]
            start = ends[i - 1] if i > 0 else 0.0
            t = 0.0 if ends[i] == start else min(max((at - start) / (ends[i] - start), 0.0), 1.0)
            gap = float(np.linalg.norm(a + t * (b - a) - np.asarray(point)))
            check(gap <= 1e-9 * max(1.0, float(np.abs(a).max())), f"pattern.notches[{n}].{name}: the notch at {at} is {gap} off its side")


def check_pieces(result, faces, piece, uv):
    reported = result["pattern"]["pieces"]
    boxes = []
    for k, stats in enumerate(reported):
        mine = faces[piece == k]
        vertices = np.unique(mine)
        undirected = np.unique(np.sort(np.concatenate([mine[:, [0, 1]], mine[:, [1, 2]], mine[:, [2, 0]]]), axis=1), axis=0)
        euler = len(vertices) - len(undirected) + len(mine)
        check((stats["vertices"], stats["edges"], stats["faces"]) == (len(vertices), len(undirected), len(mine)),
              f"piece {k}: result says V, E, F = {stats['vertices']}, {stats['edges']}, {stats['faces']}, "
              f"recomputed {len(vertices)}, {len(undirected)}, {len(mine)}")
        check(euler == 1 and stats["euler_characteristic"] == 1, f"piece {k} is not a disk: V - E + F = {euler}")
        boxes.append((uv[vertices].min(axis=0), uv[vertices].max(axis=0)))
    for i in range(len(boxes)):
        for j in range(i + 1, len(boxes)):
            apart = np.any(boxes[i][1] < boxes[j][0]) or np.any(boxes[j][1] < boxes[i][0])
            check(apart, f"pieces {i} and {j} are laid out over each other")


def boundary_loops(outline):
    """The outline edges chained into closed loops, each a list of opened vertex ids."""
    neighbours = defaultdict(list)
    for a, b in outline:
        neighbours[a].append(b)
        neighbours[b].append(a)
    loops, seen = [], set()
    for start in neighbours:
        if start in seen:
            continue
        loop, previous, at = [start], None, start
        seen.add(start)
        while True:
            step = [n for n in neighbours[at] if n != previous and (n not in seen or (n == start and len(loop) > 2))]
            if not step:
                break
            previous, at = at, step[0]
            if at == start:
                break
            loop.append(at)
            seen.add(at)
        loops.append(loop)
    return loops


def same_cycle(points, expected, tolerance):
    """Whether `points` runs around `expected` (an array of 2D points) from some start, either way."""
    if len(points) != len(expected):
        return False
    points = np.asarray(points)
    for start in np.nonzero(np.all(np.abs(expected - points[0]) <= tolerance, axis=1))[0]:
        for direction in (1, -1):
            order = (start + direction * np.arange(len(expected))) % len(expected)
            if np.all(np.abs(expected[order] - points) <= tolerance):
                return True
    return False


def check_outline_file(name, loops_found, loops, uv, seam_lines, seam_outline, tolerance, seam_outline_maybe=()):
    """loops_found: (piece or None, [[u, v], ...]) per loop read back from a file, in pattern coordinates;
    seam_lines and seam_outline: the read-back and the expected seam segments, each canonical();
    seam_outline_maybe: outline segments at split edges, which may be seam sides or detached faces."""
    check(len(loops_found) == len(loops), f"{name}: {len(loops_found)} outlines, the pattern has {len(loops)} loops")
    by_size = defaultdict(list)
    for piece, loop in loops:
        by_size[len(loop)].append((piece, uv[loop]))
    for n, (piece, points) in enumerate(loops_found):
        candidates = by_size[len(points)]
        match = next((k for k, (p, expected) in enumerate(candidates)
                      if (piece is None or p == piece) and same_cycle(points, expected, tolerance)), None)
        check(match is not None, f"{name}: outline {n} (piece {piece}, {len(points)} corners) is no loop of the pattern")
        if match is not None:
            candidates.pop(match)
    expected = sorted(tuple(float(x) for x in line) for line in seam_outline)
    maybe = sorted(tuple(float(x) for x in line) for line in seam_outline_maybe)
    found = sorted(seam_lines)
    check(len(expected) <= len(found) <= len(expected) + len(maybe),
          f"{name}: {len(found)} seam lines, the pattern has {len(expected)} seam sides"
          + (f" and {len(maybe)} outline edges at split edges" if maybe else ""))
    if len(expected) <= len(found) <= len(expected) + len(maybe):
        # Each line against its nearest unmatched seam side, either way round: where coordinates tie
        # to within rounding (a cube's unfolding lines up many ends), sorting pairs them wrongly and
        # canonical() may order a line's ends either way.
        remaining = np.array(expected + maybe).reshape(-1, 4)
        worst = 0.0
        for line in found:
            forward, backward = np.array(line), np.array(line)[[2, 3, 0, 1]]
            gaps = np.minimum(np.abs(remaining - forward).max(axis=1), np.abs(remaining - backward).max(axis=1))
            nearest = int(np.argmin(gaps))
            worst = max(worst, float(gaps[nearest]))
            remaining = np.delete(remaining, nearest, axis=0)
        check(worst <= tolerance, f"{name}: a seam line is {worst} off the pattern")


def piece_areas(result, uv, faces, piece):
    """Per piece, the area its triangles cover."""
    return [unary_union([Polygon(uv[f]) for f in faces[piece == p]]) for p in range(len(result["pattern"]["pieces"]))]


def area_of_loops(loops):
    """The area that closed loops enclose, counter-clockwise loops as outer rims and clockwise ones as holes."""
    def signed(loop):
        x, y = np.asarray(loop, dtype=float).T
        return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
    outer = [Polygon(loop) for loop in loops if len(loop) >= 3 and signed(loop) > 0]
    holes = [Polygon(loop) for loop in loops if len(loop) >= 3 and signed(loop) < 0]
    return unary_union(outer).difference(unary_union(holes))


class Allowances:
    """The job's seam allowances: every seam path's own (`allowance`), the hems' (`hem_allowance`, or
    `seam_allowance`), and per notch of the result its seam's, in the order notches are listed."""

    def __init__(self, result):
        params = result["params"]
        self.seams = [path.get("allowance", params["seam_allowance"]) for path in result["seams"]["paths"]]
        hem = params.get("hem_allowance")
        self.hem = params["seam_allowance"] if hem is None else hem
        widths = self.seams + [self.hem, params["seam_allowance"]]
        self.narrowest, self.widest = min(widths), max(widths)
        self.notches = [self.seams[k] for k, seam in enumerate(result["pattern"]["notches"])
                        for side in ("left", "right") for _ in seam[side]["points"]]


def check_cut_lines(name, loops_found, areas, allowances, tolerance):
    """loops_found: (piece or None, [[u, v], ...]) per cut line loop read back from a file; areas: per
    piece the area it covers. Whatever its corners, a cut line `allowance` outside the sew line keeps
    every point within the allowance of the piece inside it (its round offset) and reaches no farther
    than a mitre's limit, twice the allowance; no two pieces' cut lines overlap. With edges of
    different allowances, the narrowest and the widest bound it."""
    if allowances.widest <= 0:
        check(not loops_found, f"{name}: {len(loops_found)} cut lines without a seam allowance")
        return
    pieces = sorted({p for p, _ in loops_found if p is not None})
    if pieces:
        check(pieces == list(range(len(areas))), f"{name}: cut lines for pieces {pieces}")
        pairs = [(area_of_loops([l for p, l in loops_found if p == q]), areas[q]) for q in pieces]
    else:
        pairs = [(area_of_loops([l for _, l in loops_found]), unary_union(areas))]
    for n, (inside, covered) in enumerate(pairs):
        near = covered.buffer(allowances.narrowest - tolerance, resolution=32)
        far = covered.buffer(2 * allowances.widest + tolerance, resolution=64)
        short = near.difference(inside).area
        beyond = inside.difference(far).area
        check(short <= tolerance * near.length, f"{name}: cut line {n} comes nearer the sew line than the allowance (by area {short})")
        check(beyond <= tolerance * far.length, f"{name}: cut line {n} runs beyond twice the allowance (by area {beyond})")
    if pieces:
        for a in range(len(pairs)):
            for b in range(a + 1, len(pairs)):
                check(pairs[a][0].intersection(pairs[b][0]).area <= tolerance * tolerance,
                      f"{name}: the cut lines of pieces {a} and {b} overlap")


def check_labels(name, labels, areas, result):
    """labels: (piece, lines, anchor) read back from a file; one per piece, named P1, P2, ... in piece
    order, its anchor inside the piece; in the SVG its lines also say cut 1 and the units."""
    check(sorted(p for p, _, _ in labels) == list(range(len(areas))), f"{name}: labels for pieces {sorted(p for p, _, _ in labels)[:8]}")
    for p, lines, anchor in labels:
        check(lines[0] == f"P{p + 1}", f"{name}: piece {p} is labelled {lines[0]!r}")
        check(p < len(areas) and areas[p].contains(Point(anchor)), f"{name}: the label of piece {p} lies outside it")
        if len(lines) > 1:
            check((lines[1] == "cut 1" or re.fullmatch(r"cut 1, pair with P[0-9]+ mirrored", lines[1]))
                  and lines[-1] == result["pattern"]["units"], f"{name}: piece {p}'s label reads {lines}")


def check_files(folder, result, positions, uv, faces, piece, outline, source):
    scale = max(1.0, np.abs(uv).max(), np.abs(positions).max())
    tolerance = FILE_DIGITS_TOLERANCE * scale

    # OBJ: v and vt per opened vertex, then a group per piece with its faces as v/vt.
    obj_v, obj_vt, obj_faces, group = [], [], [], None
    for line in (folder / "pattern.obj").read_text().splitlines():
        words = line.split()
        if not words or words[0].startswith("#"):
            continue
        if words[0] == "v":
            obj_v.append([float(w) for w in words[1:4]])
        elif words[0] == "vt":
            obj_vt.append([float(w) for w in words[1:3]])
        elif words[0] == "g":
            group = int(words[1].removeprefix("piece_"))
        elif words[0] == "f":
            corners = [w.split("/") for w in words[1:]]
            check(all(c[0] == c[1] for c in corners), f"pattern.obj: face {line!r} has v and vt apart")
            obj_faces.append((group, tuple(int(c[0]) - 1 for c in corners)))
    check(np.array(obj_vt).shape == uv.shape and np.allclose(obj_vt, uv, rtol=0, atol=tolerance),
          "pattern.obj: vt differs from pattern.vertices")
    check(np.array(obj_v).shape == positions.shape and np.allclose(obj_v, positions, rtol=0, atol=tolerance),
          "pattern.obj: v differs from the input positions")
    expected_faces = sorted((int(piece[f]), tuple(int(v) for v in faces[f])) for f in range(len(faces)))
    check(sorted(obj_faces) == expected_faces, "pattern.obj: faces or groups differ from the pattern's")

    # The outline loops of the pattern, each with its piece; the seam sides among the outline edges.
    piece_of_vertex = np.empty(len(uv), dtype=int)
    piece_of_vertex[faces.ravel()] = np.repeat(piece, 3)
    loops = [(int(piece_of_vertex[loop[0]]), loop) for loop in boundary_loops(outline)]
    seam_edges = {frozenset(e) for e in result["seams"]["edges"]}
    split = split_edges(result)
    seam_outline = [(a, b) for a, b in outline if frozenset((int(source[a]), int(source[b]))) in seam_edges - split]
    seam_outline_maybe = [(a, b) for a, b in outline if frozenset((int(source[a]), int(source[b]))) in seam_edges & split]

    # SVG: true scale (width and height in the units), y flipped, a margin of 2 % of the larger extent
    # around the pattern and its cut lines, and below them the legend (the seams' kinds, the strain scale).
    svg = ElementTree.parse(folder / "pattern.svg").getroot()
    ns = {"svg": "http://www.w3.org/2000/svg"}
    # The cut lines are read from the DXF first: the SVG's box takes them in.
    allowances = Allowances(result)
    areas = piece_areas(result, uv, faces, piece)
    cut_tolerance = max(tolerance, 1e-6 * allowances.widest)
    space = ezdxf.readfile(folder / "pattern.dxf").modelspace()
    dxf_cuts = []
    for polyline in space.query("POLYLINE[layer=='CUT']"):
        check(polyline.is_closed, "pattern.dxf: a cut line polyline is not closed")
        dxf_cuts.append((None, [[v.dxf.location.x, v.dxf.location.y] for v in polyline.vertices]))
    check_cut_lines("pattern.dxf", dxf_cuts, areas, allowances, cut_tolerance)
    dxf_labels = []
    for text in space.query("TEXT[layer=='ANNOTATION']"):
        name = text.dxf.text
        if re.fullmatch(r"P[0-9]+", name):
            dxf_labels.append((int(name[1:]) - 1, [name], [text.dxf.align_point.x, text.dxf.align_point.y]))
    check_labels("pattern.dxf", dxf_labels, areas, result)
    # Notch marks: from each notch of the result whose seam has an allowance, half of it long.
    points = [p for seam in result["pattern"]["notches"] for side in ("left", "right") for p in seam[side]["points"]]
    marked = [p for p, width in zip(points, allowances.notches) if width > 0]
    marks = [(np.array([l.dxf.start.x, l.dxf.start.y]), np.array([l.dxf.end.x, l.dxf.end.y])) for l in space.query("LINE[layer=='NOTCH']")]
    check(len(marks) == len(marked), f"pattern.dxf: {len(marks)} notch marks for {len(marked)} notches on seams with an allowance")
    if marks and len(marks) == len(marked):
        # Each mark against its nearest notch: where seams meet at a point, sorting would pair ties wrongly;
        # there, any of the notches at its start may give its length.
        notch_points, widths = np.array(points), np.array(allowances.notches)
        for a, b in marks:
            gaps = np.abs(notch_points - a).max(axis=1)
            check(gaps.min() <= tolerance, f"pattern.dxf: a notch mark starts {gaps.min()} from every notch of the result")
            here = widths[gaps <= gaps.min() + tolerance]
            # A length between two rounded points: each coordinate off by up to the tolerance.
            check(any(abs(np.linalg.norm(b - a) - w / 2) <= 2 * math.sqrt(2) * tolerance for w in here),
                  f"pattern.dxf: a notch mark {np.linalg.norm(b - a)} long is not half its seam's allowance ({sorted(set(here))})")
    low, high = uv.min(axis=0), uv.max(axis=0)
    for _, loop in dxf_cuts:
        low, high = np.minimum(low, np.min(loop, axis=0)), np.maximum(high, np.max(loop, axis=0))
    margin = 0.02 * (high - low).max()
    width, height = high - low + 2 * margin
    units = result["pattern"]["units"]
    unit = units if units in ("mm", "cm", "in") else ""
    # The SVG's box takes in the cut lines, here known to the DXF's 9 digits.
    cut_reach = max((np.abs(loop).max() for _, loop in dxf_cuts), default=0.0)
    svg_tolerance = tolerance + 4 * FILE_DIGITS_TOLERANCE * cut_reach
    size = [re.fullmatch(r"([-+0-9.eE]+)" + unit, svg.get(k)) for k in ("width", "height")]
    check(all(size) and abs(float(size[0][1]) - width) <= svg_tolerance and float(size[1][1]) >= height - svg_tolerance,
          f"pattern.svg: size {svg.get('width')} x {svg.get('height')}, the pattern is {width:.9g} x {height:.9g} {units}")
    view_box = [float(w) for w in svg.get("viewBox").split()]
    check(view_box[:2] == [0, 0] and all(size) and np.allclose(view_box[2:], [float(size[0][1]), float(size[1][1])], rtol=0, atol=1e-9),
          f"pattern.svg: viewBox {svg.get('viewBox')}")
    legend = svg.find("svg:g[@id='legend']", ns)
    legend_ys = [float(e.get(k)) for e in (legend.iter() if legend is not None else []) for k in ("y", "y1", "y2") if e.get(k) is not None]
    check(all(y >= height - svg_tolerance for y in legend_ys), f"pattern.svg: the legend reaches up to {min(legend_ys, default=0)}, into the pattern (height {height:.9g})")
    legend_kinds = {line.get("data-reason") for line in (legend.findall("svg:line", ns) if legend is not None else [])}
    seam_kinds = [group.get("data-reason") for group in svg.find("svg:g[@id='seams']", ns).findall("svg:g", ns)]
    check(sorted(seam_kinds) == sorted(legend_kinds), f"pattern.svg: seams drawn as {sorted(seam_kinds)}, the legend names {sorted(legend_kinds)}")

    def to_pattern(x, y):
        return [float(x) + low[0] - margin, high[1] + margin - float(y)]

    svg_loops = []
    for path in svg.find("svg:g[@id='outlines']", ns).findall("svg:path", ns):
        numbers = re.findall(r"[-+0-9.eE]+", path.get("d"))
        check(path.get("d").startswith("M") and path.get("d").endswith("Z"), "pattern.svg: an outline is not one closed path")
        svg_loops.append((int(path.get("data-piece")), [to_pattern(x, y) for x, y in zip(numbers[0::2], numbers[1::2])]))
    svg_seams = [tuple(to_pattern(line.get("x1"), line.get("y1")) + to_pattern(line.get("x2"), line.get("y2")))
                 for line in svg.find("svg:g[@id='seams']", ns).iterfind(".//svg:line", ns)]
    # Seam lines compared as segments, whichever end a file writes first.
    check_outline_file("pattern.svg", svg_loops, loops, uv, sorted(canonical(s) for s in svg_seams),
                       [canonical_edge(uv, a, b) for a, b in seam_outline], svg_tolerance,
                       [canonical_edge(uv, a, b) for a, b in seam_outline_maybe])
    cut_group = svg.find("svg:g[@id='cut-lines']", ns)
    svg_cuts = []
    for path in cut_group.findall("svg:path", ns) if cut_group is not None else []:
        numbers = re.findall(r"[-+0-9.eE]+", path.get("d"))
        check(path.get("d").startswith("M") and path.get("d").endswith("Z"), "pattern.svg: a cut line is not one closed path")
        svg_cuts.append((int(path.get("data-piece")), [to_pattern(x, y) for x, y in zip(numbers[0::2], numbers[1::2])]))
    check_cut_lines("pattern.svg", svg_cuts, areas, allowances, cut_tolerance + svg_tolerance)
    labels = svg.find("svg:g[@id='labels']", ns)
    svg_labels = [(int(text.get("data-piece")), [t.text for t in text.findall("svg:tspan", ns)], to_pattern(text.get("x"), text.get("y")))
                  for text in (labels.findall("svg:text", ns) if labels is not None else [])]
    check_labels("pattern.svg", svg_labels, areas, result)

    # DXF, read by ezdxf: closed polylines on OUTLINE (sew lines) and CUT (cut lines) at the pattern's own
    # coordinates, LINEs on SEAM.
    dxf_loops = []
    for polyline in space.query("POLYLINE[layer=='OUTLINE']"):
        check(polyline.is_closed, "pattern.dxf: an outline polyline is not closed")
        dxf_loops.append((None, [[v.dxf.location.x, v.dxf.location.y] for v in polyline.vertices]))
    dxf_seams = [canonical((line.dxf.start.x, line.dxf.start.y, line.dxf.end.x, line.dxf.end.y))
                 for line in space.query("LINE[layer=='SEAM']")]
    check_outline_file("pattern.dxf", dxf_loops, loops, uv, sorted(dxf_seams),
                       [canonical_edge(uv, a, b) for a, b in seam_outline], tolerance,
                       [canonical_edge(uv, a, b) for a, b in seam_outline_maybe])
    check_aama(folder / "pattern-aama.dxf", result, loops, uv, areas, allowances, tolerance, cut_tolerance)
    if "marker" in result["pattern"]:
        check_marker(folder, result, areas, allowances.widest, tolerance)


def check_marker(folder, result, areas, allowance, tolerance):
    """The marker (with --nest-width): its DXF's pieces, one per piece, each of its piece's boundary area
    (the AAMA DXF's layer 1: the cut line, moved rigidly); inside the strip, no two overlapping, at least
    the gap apart; the utilisation the result gives equal to the pieces' area over the strip's; the SVG
    as many pieces. An outline over itself (outline_crossings) is taken as the area it covers."""
    marker = result["pattern"]["marker"]
    name = "pattern-marker.dxf"
    check(marker["nested"], f"{name}: not nested: {marker['why']}")
    space = ezdxf.readfile(folder / name).modelspace()
    strips = [Polygon([(v.dxf.location.x, v.dxf.location.y) for v in p.vertices]) for p in space.query("POLYLINE[layer=='STRIP']")]
    pieces = [Polygon([(v.dxf.location.x, v.dxf.location.y) for v in p.vertices]) for p in space.query("POLYLINE[layer=='CUT']")]
    pieces = [p if p.is_valid else p.buffer(0) for p in pieces]
    aama = ezdxf.readfile(folder / "pattern-aama.dxf")
    scale = AAMA_SCALE.get(result["pattern"]["units"], 1.0)
    boundaries = []
    for k in range(len(areas)):
        block = aama.blocks.get(f"P{k + 1}")
        loops = [Polygon([(v.dxf.location.x / scale, v.dxf.location.y / scale) for v in p.vertices])
                 for p in (block.query("POLYLINE[layer=='1']") if block is not None else [])]
        boundaries.append(max((abs(l.area) for l in loops), default=0.0))
    check(len(strips) == 1 and len(pieces) == len(areas), f"{name}: {len(strips)} strips, {len(pieces)} pieces for {len(areas)}")
    if len(strips) != 1 or not pieces:
        return
    strip = strips[0]
    width, length = marker["width"], marker["length"]
    reach = tolerance + 1e-8 * max(width, length)
    low_x, low_y, high_x, high_y = strip.bounds
    check(abs((high_x - low_x) - length) <= reach and abs((high_y - low_y) - width) <= reach,
          f"{name}: the strip is {high_x - low_x:.9g} x {high_y - low_y:.9g}, the marker {length} x {width}")
    gap = result["params"]["nest_gap"]
    for k, piece in enumerate(pieces):
        check(piece.difference(strip).area <= reach * piece.length, f"{name}: piece {k} leaves the strip")
        if allowance > 0 and k < len(boundaries):
            check(abs(piece.area - boundaries[k]) <= 1e-6 * boundaries[k] + reach * piece.length,
                  f"{name}: piece {k} has area {piece.area}, its cut line {boundaries[k]}")
    for a, piece in enumerate(pieces):
        for b in range(a + 1, len(pieces)):
            check(piece.intersection(pieces[b]).area <= reach * reach, f"{name}: pieces {a} and {b} overlap")
            check(piece.distance(pieces[b]) >= gap - reach - 1e-6 * width, f"{name}: pieces {a} and {b} are {piece.distance(pieces[b])} apart, under the gap {gap}")
    used = sum(p.area for p in pieces) / (width * length)
    check(abs(used - marker["utilisation"]) <= 1e-3 * used, f"{name}: utilisation {marker['utilisation']}, the pieces cover {used}")
    svg = ElementTree.parse(folder / "pattern-marker.svg").getroot()
    paths = svg.findall(".//{http://www.w3.org/2000/svg}g[@id='pieces']/{http://www.w3.org/2000/svg}path")
    check(len(paths) == len(pieces), f"pattern-marker.svg: {len(paths)} pieces for {len(pieces)}")


AAMA_SCALE = {"mm": 1.0, "cm": 10.0, "m": 1000.0}


def check_aama(path, result, loops, uv, areas, allowances, tolerance, cut_tolerance):
    """The AAMA / ASTM D6673 DXF: one block per piece, P1, P2, ..., each inserted once where the pattern
    lays it; in each, the boundary on layer 1 (the cut line with an allowance, else the sew line) and the
    sew line on layer 14 equal to the piece's own loops; a turn or curve point (layers 2, 3) on every
    corner of both; the piece's notches as slits on layer 4 running in from the boundary, half their
    seam's allowance deep; a grain line on layer 7 inside the piece; the piece system text on layer 1; the style
    system text naming the units. Coordinates in mm for mm, cm and m, as they are otherwise."""
    doc = ezdxf.readfile(path)
    units = result["pattern"]["units"]
    scale = AAMA_SCALE.get(units, 1.0)
    unit_text = "METRIC" if units in AAMA_SCALE else "ENGLISH" if units == "in" else units
    name = path.name
    pieces = len(result["pattern"]["pieces"])
    blocks = sorted((b.name for b in doc.blocks if not b.name.startswith("*")), key=lambda n: int(n[1:]) if re.fullmatch(r"P[0-9]+", n) else -1)
    check(blocks == [f"P{k + 1}" for k in range(pieces)], f"{name}: blocks {blocks[:8]} for {pieces} pieces")
    space = doc.modelspace()
    inserts = sorted(i.dxf.name for i in space.query("INSERT"))
    check(inserts == sorted(blocks) and all(tuple(i.dxf.insert)[:2] == (0, 0) for i in space.query("INSERT")),
          f"{name}: inserts {inserts[:8]}")
    style = [t.dxf.text for t in space.query("TEXT[layer=='1']")]
    check(f"Units: {unit_text}" in style and any(t.startswith("Style Name: ") for t in style), f"{name}: style system text {style}")
    notch_points = np.array([x for seam in result["pattern"]["notches"] for side in ("left", "right")
                             for x in seam[side]["points"]]).reshape(-1, 2)
    allowance = allowances.widest  # over 0: the pieces have cut lines
    bare_depth = 0.125 if units == "in" else 3.0 / scale
    notch_widths = np.array(allowances.notches)
    slits = 0
    for k in range(pieces):
        if f"P{k + 1}" not in blocks:
            continue
        block = doc.blocks.get(f"P{k + 1}")

        def polylines(layer):
            found = []
            for polyline in block.query(f"POLYLINE[layer=='{layer}']"):
                check(polyline.is_closed, f"{name}: a polyline of P{k + 1} on layer {layer} is not closed")
                found.append((k, [[v.dxf.location.x / scale, v.dxf.location.y / scale] for v in polyline.vertices]))
            return found
        boundary, sew = polylines("1"), polylines("14")
        mine = [(p, loop) for p, loop in loops if p == k]
        if allowance > 0:
            check(len(boundary) == 1, f"{name}: P{k + 1} has {len(boundary)} boundaries")
            if len(boundary) == 1:
                check_cut_lines(f"{name} P{k + 1}", [(None, loop) for _, loop in boundary + polylines("11")], [areas[k]],
                                allowances, cut_tolerance)
            check_outline_file(f"{name} P{k + 1} sew line", sew, mine, uv, [], [], tolerance)
        else:
            check(not sew, f"{name}: P{k + 1} has a sew line apart from its boundary without an allowance")
            check_outline_file(f"{name} P{k + 1} boundary", boundary, mine, uv, [], [], tolerance)
        corners = len(block.query("POINT[layer=='2']")) + len(block.query("POINT[layer=='3']"))
        check(corners == sum(len(loop) for _, loop in boundary + sew + polylines("11")),
              f"{name}: P{k + 1} has {corners} turn and curve points for its polylines' corners")
        for line in block.query("LINE[layer=='4']"):
            start = np.array([line.dxf.start.x, line.dxf.start.y]) / scale
            end = np.array([line.dxf.end.x, line.dxf.end.y]) / scale
            direction = (start - end) / max(np.linalg.norm(start - end), 1e-300)
            # The slit starts its seam's allowance out from the notch on the sew line: the notch of the
            # result that some allowance puts there.
            gap, width = np.inf, 0.0
            for w in sorted(set(allowances.notches)) if len(notch_points) else []:
                at = start - w * direction
                with_width = notch_points[notch_widths == w]
                g = float(np.abs(with_width - at).max(axis=1).min())
                if g < gap:
                    gap, width = g, w
            check(gap <= max(tolerance, 1e-6 * max(allowance, 1.0)) * 10, f"{name}: a notch of P{k + 1} is {gap} from every notch of the result")
            depth = width / 2 if width > 0 else bare_depth
            check(abs(np.linalg.norm(start - end) - depth) <= tolerance * 10, f"{name}: a notch of P{k + 1} is not {depth} deep")
            slits += 1
        grain = block.query("LINE[layer=='7']")
        check(len(grain) == 1, f"{name}: P{k + 1} has {len(grain)} grain lines")
        for line in grain:
            segment = LineString([(line.dxf.start.x / scale, line.dxf.start.y / scale), (line.dxf.end.x / scale, line.dxf.end.y / scale)])
            check(abs(line.dxf.start.x - line.dxf.end.x) <= tolerance, f"{name}: the grain line of P{k + 1} is not along y")
            check(areas[k].buffer(tolerance).contains(segment), f"{name}: the grain line of P{k + 1} leaves the piece")
        texts = [t.dxf.text for t in block.query("TEXT[layer=='1']")]
        check(f"Piece Name: P{k + 1}" in texts and "Quantity: 1" in texts, f"{name}: P{k + 1}'s piece system text {texts}")
    check(slits == len(notch_points), f"{name}: {slits} notches for the result's {len(notch_points)}")


def canonical(line):
    """A segment (x0, y0, x1, y1) with its ends in lexicographic order, so direction does not matter."""
    a, b = tuple(line[:2]), tuple(line[2:])
    return a + b if a <= b else b + a


def canonical_edge(uv, a, b):
    return np.array(canonical((uv[a][0], uv[a][1], uv[b][0], uv[b][1])))


def check_job(folder, mesh):
    """Every mismatch between the job's files in `folder` (result.json, pattern.obj, pattern.svg,
    pattern.dxf) and the recomputation from `mesh`; empty when they agree."""
    failures.clear()
    result = json.loads((folder / "result.json").read_text())
    input_positions = read_input_positions(mesh)
    pattern = result["pattern"]
    source = np.array(pattern["source_vertex"], dtype=int)
    positions = input_positions[source]
    uv = np.array(pattern["vertices"], dtype=float)
    faces = np.array(pattern["faces"], dtype=int)
    piece = np.array(pattern["piece"], dtype=int)
    check(len(uv) == len(source), f"{len(uv)} pattern vertices for {len(source)} source vertices")
    outline = check_metrics(result, positions, uv, faces, piece)
    check_seams(result, input_positions, source, faces, uv)
    check_pieces(result, faces, piece, uv)
    check_files(folder, result, positions, uv, faces, piece, outline, source)
    return list(failures)


def run_job(flatcut, mesh, options, folder):
    """Runs the flatten job with every pattern file, into `folder`."""
    subprocess.run([flatcut, "flatten", str(mesh), "-o", str(folder / "result.json"), "--obj", str(folder / "pattern.obj"),
                    "--svg", str(folder / "pattern.svg"), "--dxf", str(folder / "pattern.dxf"),
                    "--dxf-aama", str(folder / "pattern-aama.dxf"), *options,
                    *(["--marker-svg", str(folder / "pattern-marker.svg"), "--marker-dxf", str(folder / "pattern-marker.dxf")]
                      if "--nest-width" in options else [])], check=True)


def main():
    if len(sys.argv) < 3:
        raise SystemExit(__doc__)
    flatcut, mesh, options = sys.argv[1], Path(sys.argv[2]), sys.argv[3:]
    with tempfile.TemporaryDirectory() as scratch:
        run_job(flatcut, mesh, options, Path(scratch))
        mismatches = check_job(Path(scratch), mesh)
        result = json.loads((Path(scratch) / "result.json").read_text())
    if mismatches:
        print(f"{mesh.name}: {len(mismatches)} mismatches", *mismatches, sep="\n  ")
        sys.exit(1)
    print(f"{mesh.name}: every metric, seam side and pattern file agrees with the independent recomputation "
          f"({len(result['pattern']['faces'])} faces, {len(result['seams']['paths'])} seams, "
          f"{len(result['pattern']['pieces'])} pieces)")


if __name__ == "__main__":
    main()
