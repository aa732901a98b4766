"""The small mesh the client tests and the load benchmark submit: an n x n grid bent into a bump, 2 n^2
triangles, no curvature candidate at the rim. Imported by the Python client's tests; as a script,
`curved_patch.py N FILE` writes it as a job body (FILE ending in .json) or as an OBJ file (.obj)."""

import json
import math
import sys


def curved_patch(n=6):
    """vertices [[x, y, z], ...] and faces [[i, j, k], ...] (0-based, counter-clockwise seen from +z)."""
    vertices = [[i, j, 0.3 * math.sin(i * 0.5) * math.cos(j * 0.5)] for i in range(n + 1) for j in range(n + 1)]
    faces = []
    for i in range(n):
        for j in range(n):
            a = i * (n + 1) + j
            faces += [[a, a + n + 1, a + n + 2], [a, a + n + 2, a + 1]]
    return vertices, faces


def main(argv):
    if len(argv) != 3 or not argv[2].endswith((".json", ".obj")):
        sys.exit("usage: curved_patch.py N FILE.json|FILE.obj")
    vertices, faces = curved_patch(int(argv[1]))
    with open(argv[2], "w") as out:
        if argv[2].endswith(".json"):
            json.dump({"mesh": {"vertices": vertices, "faces": faces}}, out)
        else:
            out.writelines(f"v {x} {y} {z}\n" for x, y, z in vertices)
            out.writelines(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in faces)


if __name__ == "__main__":
    main(sys.argv)
