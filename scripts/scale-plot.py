#!/usr/bin/env python3
"""Draws the scaling table of `SCALE_TSV=FILE SCALE_ONLY=1 bash scripts/bench.sh`
as an SVG: wall time and peak memory of one round against N*M, log-log, one
line per binary (this build, and the BASELINE build when the table has one).

Usage: python3 scripts/scale-plot.py TABLE.tsv OUT.svg
Plain Python (no plotting library), so that the README's figure can be made
again anywhere.
"""
import csv
import math
import sys

WIDTH, HEIGHT = 780, 330
PANEL_W, PANEL_H = 300, 220
LEFT, TOP = 70, 40
GAP = 80
COLOURS = {"this": "#1f77b4", "base": "#d62728"}
NAMES = {"this": "start on the graph (this build)", "base": "model first (before)"}


def ticks(lo, hi):
    """Powers of ten covering [lo, hi]."""
    a, b = math.floor(math.log10(lo)), math.ceil(math.log10(hi))
    return [10.0 ** e for e in range(a, b + 1)]


def label(v):
    if v >= 1000:
        return f"{v / 1000:g}k" if v < 1e6 else f"{v / 1e6:g}M"
    return f"{v:g}"


def panel(out, x0, title, rows, key, unit):
    xs = [r["x"] for r in rows]
    ys = [r[key] for r in rows if r[key] > 0]
    if not ys:
        return
    xt, yt = ticks(min(xs), max(xs)), ticks(min(ys), max(ys))
    lx0, lx1 = math.log10(xt[0]), math.log10(xt[-1])
    ly0, ly1 = math.log10(yt[0]), math.log10(yt[-1])

    def px(x):
        return x0 + (math.log10(x) - lx0) / (lx1 - lx0) * PANEL_W

    def py(y):
        return TOP + PANEL_H - (math.log10(y) - ly0) / (ly1 - ly0) * PANEL_H

    out.append(f'<text x="{x0 + PANEL_W / 2}" y="{TOP - 14}" text-anchor="middle" '
               f'font-size="14" font-weight="bold">{title}</text>')
    out.append(f'<rect x="{x0}" y="{TOP}" width="{PANEL_W}" height="{PANEL_H}" '
               'fill="none" stroke="#444"/>')
    for t in xt:
        out.append(f'<line x1="{px(t):.1f}" y1="{TOP}" x2="{px(t):.1f}" '
                   f'y2="{TOP + PANEL_H}" stroke="#ddd"/>')
        out.append(f'<text x="{px(t):.1f}" y="{TOP + PANEL_H + 16}" '
                   f'text-anchor="middle" font-size="11">{label(t)}</text>')
    for t in yt:
        out.append(f'<line x1="{x0}" y1="{py(t):.1f}" x2="{x0 + PANEL_W}" '
                   f'y2="{py(t):.1f}" stroke="#ddd"/>')
        out.append(f'<text x="{x0 - 6}" y="{py(t) + 4:.1f}" text-anchor="end" '
                   f'font-size="11">{label(t)}</text>')
    out.append(f'<text x="{x0 + PANEL_W / 2}" y="{TOP + PANEL_H + 34}" '
               'text-anchor="middle" font-size="12">N·M (grid side × robots per class)</text>')
    out.append(f'<text x="{x0 - 48}" y="{TOP + PANEL_H / 2}" text-anchor="middle" '
               f'font-size="12" transform="rotate(-90 {x0 - 48} {TOP + PANEL_H / 2})">'
               f'{unit}</text>')
    for binary in sorted({r["binary"] for r in rows}):
        pts = sorted((r["x"], r[key], r["status"]) for r in rows
                     if r["binary"] == binary and r[key] > 0 and r["status"] != "refused")
        colour = COLOURS.get(binary, "#555")
        if len(pts) > 1:
            path = " ".join(f"{px(x):.1f},{py(y):.1f}" for x, y, _ in pts)
            out.append(f'<polyline points="{path}" fill="none" stroke="{colour}" '
                       'stroke-width="2"/>')
        for x, y, status in pts:
            fill = colour if status == "optimal" else "white"
            out.append(f'<circle cx="{px(x):.1f}" cy="{py(y):.1f}" r="4" fill="{fill}" '
                       f'stroke="{colour}" stroke-width="1.5"><title>{label(x)}: '
                       f'{y:g} {unit} ({status})</title></circle>')


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    rows = []
    with open(sys.argv[1], newline="") as f:
        for r in csv.DictReader(f, delimiter="\t"):
            try:
                wall, peak = float(r["wall_s"]), float(r["peak_MB"])
            except ValueError:
                continue
            rows.append({"x": int(r["N"]) * int(r["M"]), "binary": r["binary"],
                         "status": r["status"], "wall": wall, "peak": max(peak, 1.0)})
    if not rows:
        sys.exit("scale-plot: no rows in " + sys.argv[1])
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" '
           f'viewBox="0 0 {WIDTH} {HEIGHT}" font-family="sans-serif">',
           f'<rect width="{WIDTH}" height="{HEIGHT}" fill="white"/>']
    panel(out, LEFT, "wall time of one round", rows, "wall", "seconds")
    panel(out, LEFT + PANEL_W + GAP, "peak memory", rows, "peak", "MB")
    y = HEIGHT - 14
    x = LEFT
    for binary in sorted({r["binary"] for r in rows}):
        colour = COLOURS.get(binary, "#555")
        out.append(f'<circle cx="{x}" cy="{y - 4}" r="4" fill="{colour}"/>')
        out.append(f'<text x="{x + 8}" y="{y}" font-size="12">'
                   f'{NAMES.get(binary, binary)}</text>')
        x += 250
    out.append(f'<text x="{x}" y="{y}" font-size="12">filled: optimal, open: not</text>')
    out.append("</svg>")
    with open(sys.argv[2], "w") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
