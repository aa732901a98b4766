#!/usr/bin/env python3
"""Draws a mesh with its seams as an SVG picture (an orthographic view, faces shaded by their normal,
seams in red), from the mesh file (OBJ) and flatcut's result document. Made README's docs/cow-seams.svg:

    build/bin/flatcut flatten tests/data/cow.obj -o cow-result.json --units cm --svg docs/cow-pattern.svg --svg-strain
    python3 docs/render_seams.py tests/data/cow.obj cow-result.json docs/cow-seams.svg
"""
import json
import math
import sys


def read_obj(path):
    vertices, faces = [], []
    with open(path) as f:
        for line in f:
            fields = line.split()
            if fields and fields[0] == "v":
                vertices.append(tuple(map(float, fields[1:4])))
            elif fields and fields[0] == "f":
                corners = [int(c.split("/")[0]) - 1 for c in fields[1:]]
                faces += [(corners[0], corners[i], corners[i + 1]) for i in range(1, len(corners) - 1)]
    return vertices, faces


def main(mesh_path, result_path, out_path, yaw=-0.6, pitch=0.35, size=640):
    vertices, faces = read_obj(mesh_path)
    with open(result_path) as f:
        seams = json.load(f)["seams"]["paths"]
    cy, sy, cp, sp = math.cos(yaw), math.sin(yaw), math.cos(pitch), math.sin(pitch)

    def view(p):  # turn about y, then tilt about x; z is depth
        x, y, z = p[0] * cy + p[2] * sy, p[1], -p[0] * sy + p[2] * cy
        return x, y * cp - z * sp, y * sp + z * cp

    projected = [view(p) for p in vertices]
    xs, ys = [p[0] for p in projected], [p[1] for p in projected]
    scale = 0.9 * size / max(max(xs) - min(xs), max(ys) - min(ys))
    ox, oy = (max(xs) + min(xs)) / 2, (max(ys) + min(ys)) / 2

    def screen(p):
        return f"{size / 2 + (p[0] - ox) * scale:.1f},{size / 2 - (p[1] - oy) * scale:.1f}"

    polygons = []
    for a, b, c in faces:
        pa, pb, pc = projected[a], projected[b], projected[c]
        u = [pb[i] - pa[i] for i in range(3)]
        v = [pc[i] - pa[i] for i in range(3)]
        n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
        length = math.sqrt(sum(x * x for x in n)) or 1.0
        if n[2] / length < 0:  # facing away from the viewer (depth grows away)
            light = int(150 + 90 * min(1.0, -n[2] / length))
            depth = (pa[2] + pb[2] + pc[2]) / 3
            polygons.append((depth, f'<polygon points="{screen(pa)} {screen(pb)} {screen(pc)}" fill="rgb({light},{light},{light + 10})"/>'))
    polygons.sort(key=lambda item: -item[0])  # far ones first
    lines = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{size}" height="{size}" viewBox="0 0 {size} {size}">',
             f'<rect width="{size}" height="{size}" fill="white"/>', '<g stroke="none">']
    lines += [polygon for _, polygon in polygons]
    lines.append('</g><g fill="none" stroke="#d62728" stroke-width="2" stroke-linejoin="round" stroke-linecap="round">')
    for path in seams:
        lines.append('<polyline points="' + " ".join(screen(projected[i]) for i in path["vertices"]) + '"/>')
    lines.append("</g></svg>")
    with open(out_path, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    if len(sys.argv) != 4:
        raise SystemExit(__doc__)
    main(*sys.argv[1:])
