#!/usr/bin/env python3
"""Compares a flatten result made with seams_from=uv with the OBJ file's own sewing pattern (its vt):
the file's charts (faces joined across an edge whose ends have the same vt on both sides), the area
distortion of the file's pattern (sum |A2D - A3D| / sum A3D after one uniform scale of its vt, the one
that makes the total areas equal), the result's pieces and whether each is one chart, its area
distortion, outline crossings, and the relative difference of its seams' two sides.

Usage: file_panels.py MESH.obj RESULT.json [--svg FILE]
--svg draws the file's own pattern (its charts' outlines in vt, at the uniform scale above), to set
beside the result's (flatcut flatten --svg).
"""
import collections
import json
import math
import sys


def read_obj(path):
    positions, textures, faces = [], [], []  # faces: ((v, v, v), (t, t, t)), fan-triangulated, 0-based
    for line in open(path):
        parts = line.split()
        if not parts:
            continue
        if parts[0] == "v":
            positions.append(tuple(map(float, parts[1:4])))
        elif parts[0] == "vt":
            textures.append(tuple(map(float, parts[1:3])))
        elif parts[0] == "f":
            corners = [corner.split("/") for corner in parts[1:]]
            vs = [int(c[0]) - 1 if int(c[0]) > 0 else len(positions) + int(c[0]) for c in corners]
            ts = [int(c[1]) - 1 if int(c[1]) > 0 else len(textures) + int(c[1]) for c in corners]
            for i in range(1, len(vs) - 1):
                faces.append(((vs[0], vs[i], vs[i + 1]), (ts[0], ts[i], ts[i + 1])))
    return positions, textures, faces


def charts_of(faces):
    parent = list(range(len(faces)))

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    uses = collections.defaultdict(list)
    for f, (vs, ts) in enumerate(faces):
        for k in range(3):
            a, b, ta, tb = vs[k], vs[(k + 1) % 3], ts[k], ts[(k + 1) % 3]
            uses[(a, b, ta, tb) if a < b else (b, a, tb, ta)].append(f)
    for group in uses.values():
        for f in group[1:]:
            parent[find(f)] = find(group[0])
    return [find(f) for f in range(len(faces))]


def triangle_area(points):
    (ax, ay, *az), (bx, by, *bz), (cx, cy, *cz) = points
    if not az:
        return abs((bx - ax) * (cy - ay) - (cx - ax) * (by - ay)) / 2
    u = (bx - ax, by - ay, bz[0] - az[0])
    v = (cx - ax, cy - ay, cz[0] - az[0])
    return math.sqrt((u[1] * v[2] - u[2] * v[1]) ** 2 + (u[2] * v[0] - u[0] * v[2]) ** 2 + (u[0] * v[1] - u[1] * v[0]) ** 2) / 2


def write_outline_svg(path, textures, faces, scale):
    """The texture charts' outlines (the vt edges one triangle uses) at `scale` (an area ratio)."""
    uses = collections.Counter()
    for _, ts in faces:
        for k in range(3):
            uses[tuple(sorted((ts[k], ts[(k + 1) % 3])))] += 1
    length = math.sqrt(scale)
    points = [(u * length, v * length) for u, v in textures]
    used = {t for _, ts in faces for t in ts}
    xs, ys = [points[t][0] for t in used], [points[t][1] for t in used]
    left, bottom, width, height = min(xs), min(ys), max(xs) - min(xs), max(ys) - min(ys)
    margin = 0.02 * max(width, height)
    lines = "".join(f"M{points[a][0]:.3f} {-points[a][1]:.3f}L{points[b][0]:.3f} {-points[b][1]:.3f}"
                    for (a, b), count in uses.items() if count == 1)
    with open(path, "w") as out:
        out.write(f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="{left - margin:.3f} {-(bottom + height) - margin:.3f} '
                  f'{width + 2 * margin:.3f} {height + 2 * margin:.3f}" width="{width + 2 * margin:.1f}mm" height="{height + 2 * margin:.1f}mm">'
                  f'<path d="{lines}" fill="none" stroke="black" stroke-width="{0.002 * max(width, height):.4f}"/></svg>\n')


def main():
    mesh, result_path = sys.argv[1:3]
    positions, textures, faces = read_obj(mesh)
    chart = charts_of(faces)
    area_3d = [triangle_area([positions[v] for v in vs]) for vs, _ in faces]
    area_2d = [triangle_area([textures[t] for t in ts]) for _, ts in faces]
    scale = sum(area_3d) / sum(area_2d)
    file_distortion = sum(abs(a2 * scale - a3) for a2, a3 in zip(area_2d, area_3d)) / sum(area_3d)
    print(f"file: {len(faces)} triangles in {len(set(chart))} charts, area distortion of its own pattern {file_distortion:.4f}")
    if "--svg" in sys.argv:
        write_outline_svg(sys.argv[sys.argv.index("--svg") + 1], textures, faces, scale)

    result = json.load(open(result_path))
    pattern, metrics = result["pattern"], result["metrics"]
    charts_in_piece = collections.defaultdict(set)
    for f, piece in enumerate(pattern["piece"]):
        charts_in_piece[piece].add(chart[pattern["source_face"][f]])
    mixed = sum(1 for charts in charts_in_piece.values() if len(charts) > 1)
    print(f"result: {len(pattern['pieces'])} pieces ({mixed} holding more than one chart), area distortion "
          f"{metrics['area_distortion']:.4f}, {metrics['outline_crossings']} outline crossings, overlap share {metrics['overlap_share']:.2g}")
    differences = sorted(abs(s["difference"]) / max(s["left"], s["right"]) for s in metrics["seam_sides"] if max(s["left"], s["right"]) > 0)
    if differences:
        print(f"seam sides: median {100 * differences[len(differences) // 2]:.2f} %, "
              f"90th percentile {100 * differences[int(0.9 * (len(differences) - 1))]:.2f} %, worst {100 * differences[-1]:.2f} %")


if __name__ == "__main__":
    main()
