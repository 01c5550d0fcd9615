#!/usr/bin/python3
"""Shading-algorithm experiments: flat, Gouraud and Phong against the exact
sphere (tessellation sweep), the highlight Gouraud misses, and Mach bands.

    tools/shading/experiments.py [--out shading]

Renders in this process through the glanz Python module (scene values
changed as --set changes them; PYTHONPATH, else build/python) and writes CSV,
markdown, plots and images to --out (default: shading/ in the current
directory). Times are `time.render` from the results' stats: no process
start-up, loading or writing.
Errors are measured on linear values clamped to [0, 1] (what a display can
show), over the pixels that both images cover. Runs in about a minute.
"""
import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
SCENES = ROOT / "scenes" / "shading"
ALGORITHMS = ["flat", "gouraud", "phong"]
COLORS = {"flat": "tab:orange", "gouraud": "tab:blue", "phong": "tab:green"}

sys.path.insert(0, str(ROOT / "tools"))
from exr_io import to_srgb  # noqa: E402
import exr_io  # noqa: E402
from glanz_py import glanz, load, channels, timed  # noqa: E402


def render(scene, sets=(), **kw):
    """The channels of a render, named as in the EXR (R, G, B, object.id, ...)."""
    return channels(glanz.render(load(scene, sets), **kw))


# ---- rendering and reading ---------------------------------------------------

def rgb(ch):
    return np.clip(exr_io.rgb(ch), 0, 1)


def save_png(path, img):
    plt.imsave(str(path), to_srgb(img))


def errors(img, ref, mask):
    d = (img - ref)[mask]
    return float(np.sqrt(np.mean(d * d))), float(np.abs(d).max())


# ---- a) tessellation sweep -----------------------------------------------------

SEGMENTS = [(3, 2), (5, 3), (10, 5), (20, 10), (40, 20), (80, 40), (160, 80)]


def tessellation(tmp, out):
    scene = SCENES / "tessellation.json"
    ex = render(scene, ["objects.0.exact=true"])
    ref, ref_mask = rgb(ex), ex["object.id"] >= 0
    save_png(tmp / "exact.png", ref)
    rows = []
    for alg in ALGORITHMS:
        for u, v in SEGMENTS:
            sets = [f"shading={alg}", f"objects.0.segments=[{u},{v}]"]
            # Timed at 16 spp on one thread: long enough (tens of ms) to rise
            # above the noise of a shared machine; the error image is 1 spp.
            r, t_min, t_median = timed(load(scene, sets + ["image.spp=16"]), 3, threads=1)
            st = r.stats
            ch = render(scene, sets)
            img = rgb(ch)
            save_png(tmp / f"{alg}_{u}x{v}.png", img)
            rmse, mx = errors(img, ref, ref_mask & (ch["object.id"] >= 0))
            rows.append(dict(algorithm=alg, segments=f"{u}x{v}", triangles=st["triangles"],
                             vertex_evaluations=st["vertex_evaluations"], render_ms=1e3 * t_median,
                             render_min_ms=1e3 * t_min,
                             rmse=rmse, max=mx))
    with open(out / "tessellation.csv", "w") as f:
        keys = list(rows[0])
        f.write(",".join(keys) + "\n")
        for r in rows:
            f.write(",".join(f"{r[k]:.6g}" if isinstance(r[k], float) else str(r[k]) for k in keys) + "\n")
    md = ["| segments | triangles | flat RMSE / max | Gouraud RMSE / max | Phong RMSE / max | flat ms | Gouraud ms | Phong ms |",
          "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for u, v in SEGMENTS:
        r = {x["algorithm"]: x for x in rows if x["segments"] == f"{u}x{v}"}
        md.append(f"| {u}×{v} | {r['flat']['triangles']} | "
                  + " | ".join(f"{r[a]['rmse']:.4f} / {r[a]['max']:.3f}" for a in ALGORITHMS) + " | "
                  + " | ".join(f"{r[a]['render_ms']:.2f}" for a in ALGORITHMS) + " |")
    (out / "tessellation.md").write_text("\n".join(md) + "\n")

    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for alg in ALGORITHMS:
        rs = [r for r in rows if r["algorithm"] == alg]
        ax.loglog([r["render_ms"] for r in rs], [r["rmse"] for r in rs], "o-", color=COLORS[alg], label=alg)
        for r in rs:
            ax.annotate(r["segments"], (r["render_ms"], r["rmse"]), fontsize=7, xytext=(3, 3), textcoords="offset points")
    ax.set_xlabel("render time [ms] (median of 3 in-process renders; 256×256, 16 spp, 1 thread)")
    ax.set_ylabel("RMSE against the exact sphere")
    ax.set_title("Error against time over the tessellation sweep")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "tessellation_error_vs_time.png", dpi=110)
    plt.close(fig)

    # Contact sheet: one row per algorithm, columns = the tessellations, then the exact sphere.
    tiles = []
    for alg in ALGORITHMS:
        tiles += [str(tmp / f"{alg}_{u}x{v}.png") for u, v in SEGMENTS] + [str(tmp / "exact.png")]
    subprocess.run(["oiiotool", *tiles, "--mosaic:pad=4", f"{len(SEGMENTS) + 1}x3",
                    "-o", str(out / "tessellation_sheet.png")], check=True)
    return rows


# ---- b) missed highlight ------------------------------------------------------

def grid_obj(n, path):
    """The floor of missed_highlight.json as an n×n grid of quads, normal +y."""
    lines = []
    for j in range(n + 1):
        for i in range(n + 1):
            lines.append(f"v {-2 + 4 * i / n} 0 {2 - 4 * j / n}")
    lines.append("vn 0 1 0")
    for j in range(n):
        for i in range(n):
            a = 1 + j * (n + 1) + i
            b, c, d = a + 1, a + n + 2, a + n + 1
            lines.append(f"f {a}//1 {b}//1 {c}//1")
            lines.append(f"f {a}//1 {c}//1 {d}//1")
    path.write_text("\n".join(lines) + "\n")


def missed_highlight(tmp, out):
    scene = SCENES / "missed_highlight.json"
    # For a plane Phong shading is exact: the normal is the same everywhere.
    shots = {}
    for alg in ("gouraud", "phong"):
        shots[alg] = render(scene, [f"shading={alg}"])
    grid_obj(64, tmp / "grid64.obj")
    refc = render(scene, ["shading=phong",
                  f'objects.0={{"shape": "mesh", "file": "{tmp / "grid64.obj"}", "material": "tile"}}'])
    ref = rgb(refc)
    mask = refc["object.id"] >= 0
    g, p = rgb(shots["gouraud"]), rgb(shots["phong"])
    y = int(np.argmax(ref.max(axis=2).max(axis=1)))  # the row through the highlight's peak

    fig, axs = plt.subplots(1, 4, figsize=(13, 3.6))
    for a, (im, title) in zip(axs, [(g, "Gouraud, 2 triangles"), (p, "Phong, 2 triangles"),
                                   (np.abs(g - ref).max(axis=2), "|Gouraud − reference|"),
                                   (np.abs(p - ref).max(axis=2), "|Phong − reference|")]):
        if im.ndim == 3:
            a.imshow(to_srgb(im))
        else:
            h = a.imshow(im, cmap="magma", vmin=0, vmax=max(1e-3, float(np.abs(g - ref).max())))
            fig.colorbar(h, ax=a, fraction=0.046)
        a.axhline(y, color="w", lw=0.5, ls=":")
        a.set_title(title, fontsize=10)
        a.axis("off")
    fig.tight_layout()
    fig.savefig(out / "missed_highlight.png", dpi=100)
    plt.close(fig)

    # Gouraud on finer grids: the highlight comes back once vertices fall into it.
    ns = [1, 2, 4, 8, 16, 32, 64]
    sweep = []
    for n in ns:
        grid_obj(n, tmp / f"grid{n}.obj")
        c = render(scene, ["shading=gouraud",
                   f'objects.0={{"shape": "mesh", "file": "{tmp / f"grid{n}.obj"}", "material": "tile"}}'])
        sweep.append((n, *errors(rgb(c), ref, mask & (c["object.id"] >= 0)), rgb(c)[y]))
    pr, pm = errors(p, ref, mask & (shots["phong"]["object.id"] >= 0))

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 4))
    x = np.arange(ref.shape[1])
    a1.plot(x, ref[y, :, 1], "k", lw=2, label="reference (Phong, 64×64 grid)")
    a1.plot(x, p[y, :, 1], "--", color=COLORS["phong"], label="Phong, 2 triangles")
    for n, _, _, row in sweep:
        if n in (1, 4, 16):
            a1.plot(x, row[:, 1], color=COLORS["gouraud"], alpha=0.35 + 0.04 * n,
                    label=f"Gouraud, {n}×{n} quads")
    a1.set_xlabel(f"pixel column (row {y})")
    a1.set_ylabel("green channel, linear")
    a1.set_title("Scanline through the highlight")
    a1.legend(fontsize=8)
    a2.loglog([s[0] for s in sweep], [s[1] for s in sweep], "o-", color=COLORS["gouraud"], label="Gouraud RMSE")
    a2.loglog([s[0] for s in sweep], [s[2] for s in sweep], "s--", color=COLORS["gouraud"], label="Gouraud max")
    a2.axhline(max(pm, 1e-7), color=COLORS["phong"], ls=":", label=f"Phong, 2 triangles: max {pm:.1e}")
    a2.set_xlabel("grid quads per side")
    a2.set_ylabel("error against the reference")
    a2.set_title("Gouraud needs vertices inside the highlight")
    a2.grid(True, which="both", alpha=0.3)
    a2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "missed_highlight_sweep.png", dpi=100)
    plt.close(fig)
    return sweep, (pr, pm)


# ---- c) Mach bands ------------------------------------------------------------

def mach_bands(tmp, out):
    sq = rgb(render(SCENES / "mach_squares.json"))
    save_png(out / "mach_squares.png", sq)
    shots = {}
    for alg in ("gouraud", "phong"):
        shots[alg] = rgb(render(SCENES / "mach_sphere.json", [f"shading={alg}"]))
    shots["exact"] = rgb(render(SCENES / "mach_sphere.json", ["shading=phong", "objects.0.exact=true"]))
    save_png(out / "mach_sphere_gouraud.png", shots["gouraud"])
    save_png(out / "mach_sphere_phong.png", shots["phong"])
    row = 90

    fig, axs = plt.subplots(2, 2, figsize=(12, 6.5))
    ysq = sq.shape[0] // 2
    axs[0, 0].plot(sq[ysq, :, 1], "k")
    axs[0, 0].set_title("Squares: intensity along the middle row (a true staircase)")
    axs[1, 0].plot(np.diff(sq[ysq, :, 1]), "k")
    axs[1, 0].set_title("Squares: derivative (zero but at the steps)")
    x = np.arange(shots["gouraud"].shape[1])
    for alg, style in (("exact", "-"), ("phong", "--"), ("gouraud", "-")):
        color = "k" if alg == "exact" else COLORS[alg]
        label = {"exact": "exact sphere", "phong": "Phong, 12×6", "gouraud": "Gouraud, 12×6"}[alg]
        line = shots[alg][row, :, 1]
        axs[0, 1].plot(x, line, style, color=color, lw=1.2, label=label)
        axs[1, 1].plot(x[1:], np.diff(line), style, color=color, lw=1.2, label=label)
    axs[0, 1].set_title(f"Sphere: intensity along row {row}")
    axs[1, 1].set_title("Sphere: derivative — Gouraud's jumps at every edge (C0 kinks)")
    axs[1, 1].set_ylim(-0.03, 0.03)
    axs[0, 1].legend(fontsize=8)
    for a in axs.flat:
        a.set_xlabel("pixel column")
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "mach_bands.png", dpi=100)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--glanz", default=str(ROOT / "build" / "glanz"),
                    help="unused: renders run in this process through the glanz module")
    ap.add_argument("--out", default="shading", help="default: shading/ in the current directory")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="glanz_shading_") as t:
        tmp = Path(t)
        tessellation(tmp, out)
        print((out / "tessellation.md").read_text())
        sweep, (pr, pm) = missed_highlight(tmp, out)
        print("missed highlight: Gouraud on n×n grids (n, RMSE, max):")
        for n, r, m, _ in sweep:
            print(f"  {n:3d}  {r:.4f}  {m:.4f}")
        print(f"  Phong on 2 triangles: RMSE {pr:.2e}, max {pm:.2e}")
        mach_bands(tmp, out)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
