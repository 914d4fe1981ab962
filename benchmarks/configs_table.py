#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""The benchmark matrix (examples/bench_configs, reid/bench/pipeline_bench.hpp) as one table: one row
per configuration <descriptor>-<joints>-<gallery>-<aggregator>, joining its extract/, match/ and
aggregate/ benchmarks, sorted by any column; and a Pareto plot of accuracy against extraction time.

  benchmarks/configs_table.py m.json [more.json ...] [--sort rank1] [--ascending] [--pareto p.png]
  benchmarks/ratios.py --configs m.json --sort extract_ms      (the same, through ratios.py)

Times are Google Benchmark's cpu_time (--clock real for wall time). Columns: extract_ms (per frame), match_ms (per probe, at the largest gallery measured), aggregate_us
(per probe sequence), joints (described per frame), bytes (per signature), allocs (per frame, when
counted), rank1 / nauc (sequence decisions by the aggregator), rank1_frame / nauc_frame (single
frames). `pareto` marks the configurations no other beats on both accuracy (--accuracy, default rank1) and
extract_ms. Skipped
configurations are listed below the table with their reason. Accuracy columns sort best first,
the others smallest first, unless --ascending / --descending says otherwise.

The PNG needs matplotlib or Pillow (Debian: python3-pil, which scripts/reid.sh installs); without either the plot is written as SVG beside
the requested path and the script says so.
"""
import argparse
import json
import os
import sys

HIGHER_IS_BETTER = {"rank1", "nauc", "rank1_frame", "nauc_frame"}
COLUMNS = ["config", "extract_ms", "match_ms", "gallery", "aggregate_us", "joints", "bytes", "allocs",
           "rank1", "nauc", "rank1_frame", "nauc_frame", "pareto"]


def to_ms(t, unit):
    return t * {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[unit]


def load(paths, clock="cpu_time"):
    """config -> dict of columns; skipped: config -> reason."""
    rows, skipped = {}, {}
    for path in paths:
        with open(path) as f:
            data = json.load(f)
        for b in data.get("benchmarks", []):
            if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
                continue
            name = b.get("run_name", b["name"])
            parts = name.split("/")
            if len(parts) < 2 or parts[0] not in ("extract", "match", "aggregate"):
                continue
            stage, config = parts[0], parts[1]
            if b.get("error_occurred") or b.get("skipped"):
                skipped[name] = b.get("error_message") or b.get("skip_message") or "skipped"
                continue
            r = rows.setdefault(config, {"config": config})
            for k in ("rank1", "nauc", "rank1_frame", "nauc_frame"):
                if k in b:
                    r[k] = b[k]
            ms = to_ms(b[clock], b["time_unit"])
            if stage == "extract":
                r["extract_ms"] = ms
                r["joints"] = b.get("joints")
                r["bytes"] = b.get("bytes_per_signature")
                r["allocs"] = b.get("allocs_per_frame")
            elif stage == "match":
                size = b.get("gallery_signatures", 0)
                if size >= r.get("gallery", -1):
                    r["gallery"], r["match_ms"] = size, ms
            else:
                r["aggregate_us"] = ms * 1e3
    # A configuration whose every stage was skipped says it once, by its extract/ benchmark.
    for n in list(skipped):
        stage, config = n.split("/")[:2]
        if stage != "extract" and config not in rows and f"extract/{config}" in skipped:
            del skipped[n]
    return list(rows.values()), skipped


def mark_pareto(rows, acc="rank1"):
    pts = [r for r in rows if r.get("extract_ms") is not None and r.get(acc) is not None]
    for r in pts:
        r["pareto"] = not any(
            o is not r and o["extract_ms"] <= r["extract_ms"] and o[acc] >= r[acc] and
            (o["extract_ms"] < r["extract_ms"] or o[acc] > r[acc]) for o in pts)
    return pts


def fmt(k, v):
    if v is None:
        return ""
    if k == "pareto":
        return "*" if v else ""
    if isinstance(v, str):
        return v
    if k in HIGHER_IS_BETTER:
        return f"{100 * v:.1f}"
    if k in ("gallery", "bytes"):
        return f"{v:.0f}"
    if k in ("joints", "allocs"):
        return f"{v:.1f}" if k == "joints" else f"{v:.2f}"
    return f"{v:.3f}"


def print_table(rows, sort, ascending):
    if sort not in COLUMNS:
        sys.exit(f"configs_table: --sort {sort}: no such column (one of {', '.join(COLUMNS)})")
    desc = (sort in HIGHER_IS_BETTER) if ascending is None else not ascending
    present = [r for r in rows if r.get(sort) is not None]
    missing = [r for r in rows if r.get(sort) is None]
    present.sort(key=lambda r: r[sort], reverse=desc)
    cols = [c for c in COLUMNS if any(r.get(c) is not None for r in rows)]
    print("| " + " | ".join(c if c not in HIGHER_IS_BETTER else c + " (%)" for c in cols) + " |")
    print("|" + "---|" * len(cols))
    for r in present + missing:
        print("| " + " | ".join(fmt(c, r.get(c)) for c in cols) + " |")


def svg_plot(pts, path, acc):
    w, h, m = 900, 600, 70
    xs = [p["extract_ms"] for p in pts]
    x0, x1 = min(xs) * 0.9, max(xs) * 1.1
    import math
    lx0, lx1 = math.log10(x0), math.log10(x1)
    X = lambda v: m + (math.log10(v) - lx0) / (lx1 - lx0) * (w - 2 * m)
    Y = lambda v: h - m - v * (h - 2 * m)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="11">',
           f'<rect width="{w}" height="{h}" fill="white"/>',
           f'<line x1="{m}" y1="{h - m}" x2="{w - m}" y2="{h - m}" stroke="black"/>',
           f'<line x1="{m}" y1="{m}" x2="{m}" y2="{h - m}" stroke="black"/>',
           f'<text x="{w / 2}" y="{h - 25}" text-anchor="middle">extraction time per frame (ms, log scale)</text>',
           f'<text x="20" y="{h / 2}" transform="rotate(-90 20 {h / 2})" text-anchor="middle">{acc} (%)</text>']
    for t in range(0, 101, 20):
        out.append(f'<text x="{m - 8}" y="{Y(t / 100) + 4}" text-anchor="end">{t}</text>')
    e = math.floor(lx0)
    while e <= lx1:
        for k in (1, 2, 5):
            v = k * 10 ** e
            if x0 <= v <= x1:
                out.append(f'<text x="{X(v)}" y="{h - m + 16}" text-anchor="middle">{v:g}</text>')
        e += 1
    front = sorted((p for p in pts if p.get("pareto")), key=lambda p: p["extract_ms"])
    if len(front) > 1:
        out.append('<polyline fill="none" stroke="#c33" points="' +
                   " ".join(f"{X(p['extract_ms']):.1f},{Y(p[acc]):.1f}" for p in front) + '"/>')
    for p in pts:
        c = "#c33" if p.get("pareto") else "#36c"
        out.append(f'<circle cx="{X(p["extract_ms"]):.1f}" cy="{Y(p[acc]):.1f}" r="4" fill="{c}"/>')
        if p.get("pareto"):
            out.append(f'<text x="{X(p["extract_ms"]) + 6:.1f}" y="{Y(p[acc]) - 6:.1f}">{p["config"]}</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def png_plot(pts, path, title, acc):
    """The plot of svg_plot as a PNG, drawn with Pillow (Debian: python3-pil, a small package)."""
    from PIL import Image, ImageDraw, ImageFont
    import math
    w, h, m = 900, 600, 70
    xs = [p["extract_ms"] for p in pts]
    x0, x1 = min(xs) * 0.9, max(xs) * 1.1
    lx0, lx1 = math.log10(x0), math.log10(x1)
    if lx1 <= lx0:
        lx1 = lx0 + 1.0
    X = lambda v: m + (math.log10(v) - lx0) / (lx1 - lx0) * (w - 2 * m)
    Y = lambda v: h - m - v * (h - 2 * m)
    img = Image.new("RGB", (w, h), "white")
    d = ImageDraw.Draw(img)
    font = ImageFont.load_default()
    def text(x, y, s, anchor="l"):
        tw = d.textlength(s, font=font)
        dx = {"l": 0, "m": -tw / 2, "r": -tw}[anchor]
        d.text((x + dx, y - 5), s, fill="black", font=font)
    d.line([(m, h - m), (w - m, h - m)], fill="black")
    d.line([(m, m), (m, h - m)], fill="black")
    text(w / 2, 20, title, "m")
    text(w / 2, h - 25, "extraction time per frame (ms, log scale)", "m")
    label = Image.new("RGB", (int(d.textlength(f"{acc} (%)", font=font)) + 4, 14), "white")
    ImageDraw.Draw(label).text((2, 1), f"{acc} (%)", fill="black", font=font)
    img.paste(label.rotate(90, expand=True), (14, int(h / 2 - label.width / 2)))
    for t in range(0, 101, 20):
        text(m - 8, Y(t / 100), str(t), "r")
        d.line([(m - 4, Y(t / 100)), (m, Y(t / 100))], fill="black")
    e = math.floor(lx0)
    while e <= lx1:
        for k in (1, 2, 5):
            v = k * 10 ** e
            if x0 <= v <= x1:
                text(X(v), h - m + 14, f"{v:g}", "m")
                d.line([(X(v), h - m), (X(v), h - m + 4)], fill="black")
        e += 1
    front = sorted((p for p in pts if p.get("pareto")), key=lambda p: p["extract_ms"])
    if len(front) > 1:
        d.line([(X(p["extract_ms"]), Y(p[acc])) for p in front], fill=(204, 51, 51), width=1)
    for p in pts:
        c = (204, 51, 51) if p.get("pareto") else (51, 102, 204)
        x, y = X(p["extract_ms"]), Y(p[acc])
        d.ellipse([(x - 4, y - 4), (x + 4, y + 4)], fill=c)
        if p.get("pareto"):
            text(x + 6, y - 8, p["config"])
    img.save(path)


def pareto_plot(pts, path, title, acc):
    if not pts:
        print("configs_table: no configuration with both rank1 and extract_ms: no plot", file=sys.stderr)
        return
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        try:
            png_plot(pts, path, title, acc)
            print(f"configs_table: wrote {path} (Pillow)", file=sys.stderr)
            return
        except ImportError:
            pass
        svg = os.path.splitext(path)[0] + ".svg"
        svg_plot(pts, svg, acc)
        print(f"configs_table: neither matplotlib nor Pillow is installed (Debian: sudo apt-get install "
              f"python3-pil), so no PNG; wrote the plot as SVG to {svg}", file=sys.stderr)
        return
    fig, ax = plt.subplots(figsize=(9, 6))
    for p in pts:
        ax.scatter(p["extract_ms"], 100 * p[acc], color="C3" if p.get("pareto") else "C0", s=18)
    front = sorted((p for p in pts if p.get("pareto")), key=lambda p: p["extract_ms"])
    ax.plot([p["extract_ms"] for p in front], [100 * p[acc] for p in front], color="C3", lw=1)
    for p in front:
        ax.annotate(p["config"], (p["extract_ms"], 100 * p[acc]), fontsize=7, xytext=(4, 4),
                    textcoords="offset points")
    ax.set_xscale("log")
    ax.set_xlabel("extraction time per frame (ms)")
    ax.set_ylabel(f"{acc} (%)")
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"configs_table: wrote {path}", file=sys.stderr)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("json", nargs="+")
    ap.add_argument("--sort", default="rank1")
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--ascending", action="store_true", default=None)
    g.add_argument("--descending", dest="ascending", action="store_false")
    ap.add_argument("--pareto", metavar="PNG")
    ap.add_argument("--clock", choices=("cpu", "real"), default="cpu",
                    help="times from cpu_time (default: steadier on a shared machine) or real_time")
    ap.add_argument("--accuracy", choices=sorted(HIGHER_IS_BETTER), default="rank1",
                    help="the accuracy column of the Pareto front and plot (default rank1)")
    ap.add_argument("--title", default="reid configurations: accuracy against extraction time")
    a = ap.parse_args(argv)
    rows, skipped = load(a.json, a.clock + "_time")
    if not rows and not skipped:
        sys.exit("configs_table: no extract/, match/ or aggregate/ benchmarks in " + ", ".join(a.json))
    pts = mark_pareto(rows, a.accuracy)
    print_table(rows, a.sort, a.ascending)
    if skipped:
        print()
        print("Skipped:")
        for n, why in sorted(skipped.items()):
            print(f"- {n}: {why}")
    if a.pareto:
        pareto_plot(pts, a.pareto, a.title, a.accuracy)


if __name__ == "__main__":
    main()
