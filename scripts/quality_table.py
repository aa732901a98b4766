#!/usr/bin/env python3
"""The quality and time table of docs/benchmarks.md, made from flatcut's own result files.

Runs `flatcut flatten` (default options, or another --strategy) on every mesh of a folder and writes the
table between the markers <!-- quality-table --> and <!-- /quality-table --> of a Markdown file
(<!-- quality-table auto --> and <!-- /quality-table auto --> for --strategy auto), with the date, the
commit and the machine; or, with --check, fails if the table there no longer matches what the build
gives (the numbers within the drift the rounds show between CPUs, the times not compared).

usage: quality_table.py FLATCUT --update FILE [--strategy NAME | --overlap-free] [--meshes DIR] [--repeat N] [--skip MESH]...
       quality_table.py FLATCUT --check FILE [--strategy NAME | --overlap-free] [--meshes DIR] [--max-faces N]
(--overlap-free: the default strategy with overlap_free, between <!-- quality-table overlap-free --> and its end.)
"""
import argparse
import json
import os
import platform
import re
import subprocess
import sys
import tempfile
from datetime import date
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
HEADER = ("| mesh | triangles | area distortion | edge-length distortion | flipped | L∞ stretch | outline crossings "
          "| overlap share | seam length | seam smoothness | pieces | strain cuts | flip cuts | overlap splits | injective pass "
          "| worst strain | pieces over bound | time |")
COLUMNS = HEADER.strip("| ").split(" | ")


def markers(strategy):
    suffix = f" {strategy}" if strategy else ""
    return f"<!-- quality-table{suffix} -->", f"<!-- /quality-table{suffix} -->"
MESH_SUFFIXES = (".obj", ".off", ".ply", ".stl")


def significant(value, digits=3):
    """A number to `digits` significant figures, with thousands separators."""
    if value == 0:
        return "0"
    rounded = float(f"{value:.{digits}g}")
    decimals = max(0, digits - 1 - int(f"{abs(rounded):e}".split("e")[1]))
    return f"{rounded:,.{decimals}f}"


def seconds(ms):
    return "< 0.01 s" if ms < 10 else f"{significant(ms / 1000, 2)} s"


def flags_of(variant):
    """flatcut's flags for a table's variant: a strategy's name, "overlap-free", or "" (the defaults)."""
    if variant == "overlap-free":
        return ["--overlap-free"]
    return ["--strategy", variant] if variant else []


def run(flatcut, mesh, repeat, variant):
    """The result document of the flatten job, and its median total time over `repeat` runs."""
    times, result = [], None
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "result.json"
        for _ in range(repeat):
            subprocess.run([flatcut, "flatten", str(mesh), "-o", str(out)] + flags_of(variant), check=True, capture_output=True,
                           env=dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1"))
            result = json.loads(out.read_text())
            times.append(result["timings_ms"]["total"])
    return result, sorted(times)[len(times) // 2]


def row(mesh, result, ms):
    m, f = result["metrics"], result["flattening"]
    strains = [p["strain"] for p in f["pieces"]]
    return [mesh.name, f"{result['input']['faces']:,}", f"{m['area_distortion']:.3f}", f"{m['edge_length_distortion']:.3f}",
            str(m["flipped_triangles"]), significant(m["stretch_linf"]), str(m["outline_crossings"]),
            f"{100 * m['overlap_share']:.2f} %", significant(result["seams"]["length"]),
            f"{result['seams']['smoothness']:.3f}", str(len(result["pattern"]["pieces"])),
            str(f["strain_cuts"]), str(f["flip_cuts"]), str(f["overlap_cuts"]), "yes" if f["injective_pass"] else "no",
            f"{max(s['at_quantile'] for s in strains):.3f}", str(sum(s["status"] != "converged" for s in strains)),
            seconds(ms)]


def table(rows, note):
    lines = [note, "", HEADER, "|---|" + "---:|" * 13 + "---|---:|---:|---:|"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def commit():
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def machine():
    model = "unknown CPU"
    try:
        model = next(line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return f"{model}, {os.cpu_count()} cores, {platform.system()} {platform.release()}"


def parse_table(text, strategy):
    """The rows of the table between the markers, by mesh name."""
    begin, end_marker = markers(strategy)
    start, end = text.index(begin), text.index(end_marker)
    rows = {}
    for line in text[start:end].splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == len(COLUMNS) and cells[0] not in ("mesh",) and not cells[0].startswith("---"):
            rows[cells[0]] = cells
    return rows


def number(cell):
    return float(re.sub(r"[^0-9.eE+-]", "", cell.replace(",", "")) or "nan")


def mismatches(documented, measured):
    """Cells that moved by more than the CPU-to-CPU drift of the rounds: metrics by 25 % (and 0.005
    absolute), counts by 4 or 25 %; the triangle count and the injective pass exactly."""
    found = []
    for k, (doc, new) in enumerate(zip(documented, measured)):
        name = COLUMNS[k]
        if name in ("mesh", "time"):
            continue
        if name in ("triangles", "injective pass", "flipped"):
            if doc != new:
                found.append(f"{name}: the docs say {doc}, the build gives {new}")
            continue
        a, b = number(doc), number(new)
        count = name in ("outline crossings", "pieces", "strain cuts", "flip cuts", "overlap splits", "pieces over bound")
        allowed = max(4.0, 0.25 * a) if count else max(0.005 if "%" not in doc else 0.5, 0.25 * a)
        if abs(a - b) > allowed:
            found.append(f"{name}: the docs say {doc}, the build gives {new}")
    return found


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("flatcut")
    parser.add_argument("--update", type=Path)
    parser.add_argument("--check", type=Path)
    parser.add_argument("--meshes", type=Path, default=ROOT / "tests" / "data")
    parser.add_argument("--repeat", type=int, default=3, help="runs per mesh for the median time (--update)")
    parser.add_argument("--max-faces", type=int, default=0, help="--check: skip the documented rows above this")
    parser.add_argument("--strategy", default="", help="the strategy's own table (default: the default strategy's)")
    parser.add_argument("--overlap-free", action="store_true", help="the default strategy with overlap_free: its own table")
    parser.add_argument("--skip", action="append", default=[], help="--update: leave this mesh out (a file name)")
    args = parser.parse_args()
    if args.overlap_free:
        if args.strategy:
            parser.error("--overlap-free has a table of the default strategy only")
        args.strategy = "overlap-free"
    if bool(args.update) == bool(args.check):
        parser.error("give one of --update FILE and --check FILE")
    meshes = sorted((p for p in args.meshes.iterdir() if p.suffix.lower() in MESH_SUFFIXES),
                    key=lambda p: (p.stat().st_size, p.name))
    if args.update:
        rows = []
        for mesh in meshes:
            if mesh.name in args.skip:
                continue
            result, ms = run(args.flatcut, mesh, args.repeat, args.strategy)
            rows.append(row(mesh, result, ms))
            print(" | ".join(rows[-1]), file=sys.stderr)
        rows.sort(key=lambda r: int(r[1].replace(",", "")))  # by triangle count
        note = (f"Made by `scripts/quality_table.py` on {date.today().isoformat()} at commit {commit()} on {machine()}: "
                f"{'the default strategy with `overlap_free`' if args.strategy == 'overlap-free' else f'strategy `{args.strategy}`' if args.strategy else 'the default strategy'}, one thread, "
                f"the median time of {args.repeat} runs.")
        text = args.update.read_text()
        begin, end_marker = markers(args.strategy)
        start, end = text.index(begin) + len(begin), text.index(end_marker)
        args.update.write_text(text[:start] + "\n" + table(rows, note) + "\n" + text[end:])
        return 0
    documented = parse_table(args.check.read_text(), args.strategy)
    failures = []
    for mesh in meshes:
        if mesh.name not in documented:
            failures.append(f"{mesh.name}: no row in {args.check}")
            continue
        if args.max_faces and number(documented[mesh.name][1]) > args.max_faces:
            continue
        result, ms = run(args.flatcut, mesh, 1, args.strategy)
        failures += [f"{mesh.name}: {m}" for m in mismatches(documented[mesh.name], row(mesh, result, ms))]
    if failures:
        print(f"{args.check} no longer matches the build (run scripts/quality_table.py --update):", *failures, sep="\n  ")
        return 1
    print(f"{args.check}: every row within the rounds' drift of what the build gives")
    return 0


if __name__ == "__main__":
    sys.exit(main())
