#!/usr/bin/env python3
"""Draws a DXF as ezdxf reads it back, as an SVG picture: every LINE and POLYLINE of the modelspace and
of the blocks its INSERTs place, coloured by layer, and its TEXT. Made docs/tshirt-aama.svg and
docs/tshirt-dxf.svg from the two DXFs, so that the pictures show what a CAD reader finds in them:

    build/bin/flatcut flatten tests/data/tshirt.obj -o tshirt.json --dxf tshirt.dxf --dxf-aama tshirt-aama.dxf
    python3 docs/render_dxf.py tshirt-aama.dxf docs/tshirt-aama.svg
    python3 docs/render_dxf.py tshirt.dxf docs/tshirt-dxf.svg
"""
import sys
from xml.sax.saxutils import escape

import ezdxf

# The layers' colours here. AAMA: boundary black, notches red, grain blue, sew line dashed grey,
# annotation green. The plain DXF: cut lines black, sew lines dashed grey, seams red, notches black,
# labels green. Any other layer grey.
COLOURS = {"1": "black", "4": "red", "7": "blue", "11": "black", "14": "grey", "15": "green",
           "CUT": "black", "OUTLINE": "grey", "SEAM": "red", "NOTCH": "black", "ANNOTATION": "green"}
DASHED = {"14", "OUTLINE"}


def entities(doc):
    for entity in doc.modelspace():
        if entity.dxftype() == "INSERT":
            yield from entity.virtual_entities()
        else:
            yield entity


def main(source, target):
    doc = ezdxf.readfile(source)
    paths, texts, xs, ys = [], [], [], []
    for entity in entities(doc):
        layer, kind = entity.dxf.layer, entity.dxftype()
        if kind == "LINE":
            points = [entity.dxf.start, entity.dxf.end]
        elif kind == "POLYLINE":
            points = [v.dxf.location for v in entity.vertices] + ([entity.vertices[0].dxf.location] if entity.is_closed else [])
        elif kind == "TEXT":
            texts.append((entity.dxf.align_point if entity.dxf.halign else entity.dxf.insert, entity.dxf.height, entity.dxf.text, layer))
            continue
        else:
            continue
        xs += [p[0] for p in points]
        ys += [p[1] for p in points]
        paths.append((points, layer))
    low_x, low_y, high_x, high_y = min(xs), min(ys), max(xs), max(ys)
    margin = 0.02 * max(high_x - low_x, high_y - low_y)
    width, height = high_x - low_x + 2 * margin, high_y - low_y + 2 * margin
    stroke = 0.002 * max(width, height)
    x = lambda p: f"{p[0] - low_x + margin:.4f}"
    y = lambda p: f"{high_y - p[1] + margin:.4f}"
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {width:.4f} {height:.4f}" width="800">',
           f'<rect width="{width:.4f}" height="{height:.4f}" fill="white"/>']
    for points, layer in paths:
        dash = f' stroke-dasharray="{4 * stroke:.4f} {2 * stroke:.4f}"' if layer in DASHED else ""
        d = " ".join(("M" if i == 0 else "L") + f"{x(p)} {y(p)}" for i, p in enumerate(points))
        out.append(f'<path d="{d}" fill="none" stroke="{COLOURS.get(layer, "grey")}" stroke-width="{stroke:.4f}"{dash}/>')
    for at, size, text, layer in texts:
        out.append(f'<text x="{x(at)}" y="{y(at)}" font-size="{size:.4f}" font-family="sans-serif" text-anchor="middle" '
                   f'fill="{COLOURS.get(layer, "grey")}">{escape(text)}</text>')
    out.append("</svg>")
    with open(target, "w") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main(*sys.argv[1:3])
