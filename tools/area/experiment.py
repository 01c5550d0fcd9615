#!/usr/bin/python3
"""Area-light sampling strategies compared as error against render time.

    tools/area/experiment.py --scene scenes/area/occluder.json --light 1 \\
        --strategies uniform,stratified,solid-angle,sobol,analytic --samples 1,4,16,64 \\
        [--out area/occluder] [--compare scenes/area/far_light_point.json]

Every image is rendered at the scene's size with spp 1 (the pixel centre), so
all of the error comes from the light's samples. For each strategy and sample
count (lights.N.sampling, lights.N.samples) it renders

  - shadowed and unshadowed (lights.N.shadows=false), three times each, in
    this process through the glanz module; the time is the median (and the
    minimum) of `time.render` in the result's stats (all cores unless
    --threads), without process start-up, loading or writing; the image is
    the same each time (renders are deterministic).

The unshadowed images are compared with the exact integral (sampling
analytic, shadows false), the shadowed ones with a high-sample reference:
sobol with 2 × --ref-samples points, rendered as two independent halves
with image.seed 1 and 2: the runs it judges have seed 0, and every random
choice is keyed by the seed, so the reference shares no Sobol points with
them. The halves' difference estimates the reference's own error, which is
reported. References are cached under build/area-cache/, keyed by a hash of
the scene file's content, the settings and the glanz module.

Errors are over all pixels and channels of the linear, unclamped image:
RMSE, relMSE = mean((x - ref)² / (ref² + 1e-3)), and max |x - ref|.
Efficiency is 1 / (MSE · time in seconds).

Writes to --out (default: area/<scene> in the current directory): results.csv, error_vs_time.png, error_16.png (false-colour
|x - ref| of the 16-sample renders; with --error-pngs also one full-size
error_16_<strategy>.png each), reference.png, summary.md, and with --compare
compare.png.
"""
import argparse
import hashlib
import json
import math
import statistics
import sys
from pathlib import Path

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
from exr_io import to_srgb  # noqa: E402
from glanz_py import glanz, load, timed  # noqa: E402
sys.path.insert(0, str(Path(__file__).resolve().parent))
from strategies import strategy_sets  # noqa: E402

AREA_TYPES = {"quad", "disk", "triangle", "mesh"}
STRATEGIES = ["uniform", "stratified", "solid-angle", "sobol", "analytic", "adaptive", "adaptive-unbiased"]
COLORS = {"uniform": "tab:red", "stratified": "tab:orange", "solid-angle": "tab:blue", "sobol": "tab:green",
          "analytic": "tab:purple", "adaptive": "tab:brown", "adaptive-unbiased": "tab:pink"}


REPEATS = 3


# ---- errors --------------------------------------------------------------------

def errors(img, ref):
    d = img.astype(np.float64) - ref.astype(np.float64)
    mse = float(np.mean(d * d))
    relmse = float(np.mean(d * d / (ref.astype(np.float64) ** 2 + 1e-3)))
    return dict(mse=mse, rmse=math.sqrt(mse), relmse=relmse, max=float(np.abs(d).max()))


def time_at_rmse(rows, target):
    """The time at which a strategy's curve reaches `target` RMSE, linear in
    log-log between the measured points; None outside the measured range."""
    pts = sorted((r["rmse"], r["time_s"]) for r in rows if r["rmse"] > 0)
    for (e0, t0), (e1, t1) in zip(pts, pts[1:]):
        if e0 <= target <= e1 and e1 > e0:
            a = (math.log(target) - math.log(e0)) / (math.log(e1) - math.log(e0))
            return math.exp(math.log(t0) + a * (math.log(t1) - math.log(t0)))
    return None


# ---- the reference ---------------------------------------------------------------

def cached_render(args, scene_text, sets, label, seed=0):
    """Renders once and keeps the image in the cache, keyed by the scene text,
    the settings, the seed and the glanz module's bytes (a rebuilt renderer
    renders its references anew)."""
    key = hashlib.sha256(json.dumps([scene_text, sets, seed, args.glanz_id], sort_keys=True).encode()).hexdigest()[:16]
    npy = args.cache / f"{Path(args.scene).stem}-{label}-{key}.npy"
    if not npy.exists():
        print(f"  reference {label}: rendering {npy.name}", flush=True)
        r = glanz.render(load(args.scene, sets), threads=args.threads or 0, seed=seed)
        np.save(npy, r.image)
    return np.load(npy)


def shadowed_reference(args, scene_text, base_sets):
    """Mean of two independent sobol halves (seeds 1 and 2) and the estimated RMSE of that mean."""
    n = args.light
    sets = base_sets + [f"lights.{n}.sampling=sobol", f"lights.{n}.samples={args.ref_samples}"]
    halves = [cached_render(args, scene_text, sets, f"sobol{args.ref_samples}-seed{h + 1}", seed=h + 1)
              for h in range(2)]
    a, b = (x.astype(np.float64) for x in halves)
    return ((a + b) / 2).astype(np.float32), math.sqrt(float(np.mean((a - b) ** 2)) / 4)


# ---- the sweep -------------------------------------------------------------------

def sweep(args, base_sets, ref, ref_unshadowed):
    n = args.light
    rows, images = [], {}
    for strategy in args.strategies:
        for samples in args.samples:
            sets = base_sets + [f"{k}={json.dumps(v)}" for k, v in strategy_sets(n, strategy)] + [
                f"lights.{n}.samples={samples}"]
            for shadows in (True, False):
                scene = load(args.scene, sets + ([] if shadows else [f"lights.{n}.shadows=false"]))
                r, t_min, t = timed(scene, REPEATS, threads=args.threads or 0)
                img = r.image
                e = errors(img, ref if shadows else ref_unshadowed)
                rows.append(dict(strategy=strategy, samples=samples, shadows=shadows, time_s=t,
                                 time_min_s=t_min, shadow_rays=r.stats["rays"]["shadow"], **e,
                                 efficiency=(1 / (e["mse"] * t)) if e["mse"] > 0 else math.inf))
                if samples == 16:
                    images[(strategy, shadows)] = img
                print(f"  {strategy:11s} N={samples:3d} shadows={str(shadows):5s} {1e3 * t:8.1f} ms  "
                      f"RMSE {e['rmse']:.3e}  relMSE {e['relmse']:.3e}  max {e['max']:.3f}", flush=True)
    return rows, images


# ---- output ----------------------------------------------------------------------

def write_csv(rows, path):
    keys = list(rows[0])
    with open(path, "w") as f:
        f.write(",".join(keys) + "\n")
        for r in rows:
            f.write(",".join(f"{r[k]:.6g}" if isinstance(r[k], float) else str(r[k]) for k in keys) + "\n")


def plot(args, rows, path, title):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4))
    for ax, shadows, what in ((axes[0], True, f"shadowed, against sobol {2 * args.ref_samples}"),
                              (axes[1], False, "unshadowed, against analytic")):
        for s in args.strategies:
            rs = [r for r in rows if r["strategy"] == s and r["shadows"] == shadows and r["rmse"] > 0]
            if not rs:
                continue
            ax.loglog([1e3 * r["time_s"] for r in rs], [r["rmse"] for r in rs], "o-", color=COLORS.get(s), label=s)
            for r in rs:
                ax.annotate(str(r["samples"]), (1e3 * r["time_s"], r["rmse"]), fontsize=7, xytext=(3, 3),
                            textcoords="offset points")
        ax.set_xlabel(f"render time [ms] (median of {REPEATS}, spp 1, "
                      f"{args.threads or 'all'} threads)")
        ax.set_ylabel("RMSE")
        ax.set_title(what, fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    if not any(r["rmse"] > 0 for r in rows if not r["shadows"] and r["strategy"] == "analytic"):
        axes[1].text(0.02, 0.02, "analytic: exact (RMSE 0)", transform=axes[1].transAxes, fontsize=8)
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def error_images(args, images, ref, path):
    """|x - ref| (mean over the channels) of the 16-sample shadowed renders on
    one logarithmic colour scale over three decades, up to the 99th
    percentile of the largest error image; errors below the scale (and exact
    zeros) take its darkest colour."""
    diffs = {s: np.abs(images[(s, True)] - ref).mean(axis=2) for s in args.strategies if (s, True) in images}
    if not diffs:
        return None
    vmax = max(float(np.percentile(d, 99)) for d in diffs.values()) or 1.0
    norm = matplotlib.colors.LogNorm(vmin=vmax * 1e-3, vmax=vmax, clip=True)
    cmap = plt.get_cmap("inferno")
    # The reference first, then one panel per strategy, three to a row.
    h, w = ref.shape[:2]
    cols = 3
    rows = (len(diffs) + 1 + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols, 3.6 * rows * h / w + 0.6), squeeze=False)
    axes = axes.ravel()
    axes[0].imshow(to_srgb(ref), interpolation="nearest")
    axes[0].set_title("reference", fontsize=9)
    for ax, (s, d) in zip(axes[1:], diffs.items()):
        im = ax.imshow(np.maximum(d, vmax * 1e-3), cmap=cmap, norm=norm, interpolation="nearest")
        ax.set_title(f"{s}, N = 16", fontsize=9)
        if args.error_pngs:
            plt.imsave(str(path.parent / f"error_16_{s}.png"), cmap(norm(np.maximum(d, vmax * 1e-3))))
    for ax in axes:
        ax.axis("off")
    fig.colorbar(im, ax=list(axes), fraction=0.02, pad=0.01, label="|x − ref| (mean of R, G, B)")
    fig.savefig(path, dpi=100, bbox_inches="tight")
    plt.close(fig)
    return vmax


def markdown(args, rows, ref_rmse, targets, compare, vmax, scene_desc):
    md = [f"## {Path(args.scene).name}, light {args.light}", ""]
    if scene_desc:
        md += [scene_desc, ""]
    md += [f"spp 1, {args.threads or 'all'} threads, time = median of {REPEATS} renders (`time.render`). "
           f"Shadowed reference: sobol, 2 × {args.ref_samples} samples in two independent halves "
           f"(its own RMSE ≈ {ref_rmse:.2e}, from the halves' difference). Unshadowed reference: analytic.", ""]

    def table(title, shadows, cell):
        """A strategy × samples markdown table of cell(row) under `title`."""
        out = [title, "", "| strategy | " + " | ".join(f"N = {n}" for n in args.samples) + " |",
               "| --- |" + " --- |" * len(args.samples)]
        for s in args.strategies:
            cells = [cell(next(r for r in rows if r["strategy"] == s and r["samples"] == n and r["shadows"] == shadows))
                     for n in args.samples]
            out.append(f"| {s} | " + " | ".join(cells) + " |")
        return out

    for shadows in (True, False):
        md += table(f"### {'Shadowed' if shadows else 'Unshadowed'}: RMSE / relMSE / max, time [ms]", shadows,
                    lambda r: f"{r['rmse']:.2e} / {r['relmse']:.1e} / {r['max']:.2f}, {1e3 * r['time_s']:.0f}")
        md += [""] + table(f"Efficiency 1/(MSE·time [s]), {'shadowed' if shadows else 'unshadowed'}:", shadows,
                           lambda r: "exact" if math.isinf(r["efficiency"]) else f"{r['efficiency']:.3g}")
        md.append("")
    if targets:
        md += ["### Time to reach an RMSE (shadowed; log-log interpolation between the measured points)", "",
               "| strategy | " + " | ".join(f"RMSE {t:.1e}: ms (× uniform's speed)" for t in targets) + " |",
               "| --- |" + " --- |" * len(targets)]
        shadowed = [r for r in rows if r["shadows"]]
        base = {t: time_at_rmse([r for r in shadowed if r["strategy"] == "uniform"], t) for t in targets}
        for s in args.strategies:
            cells = []
            for t in targets:
                x = time_at_rmse([r for r in shadowed if r["strategy"] == s], t)
                if x is None:
                    cells.append("outside")
                elif base[t]:
                    cells.append(f"{1e3 * x:.0f} (× {base[t] / x:.1f})")
                else:
                    cells.append(f"{1e3 * x:.0f}")
            md.append(f"| {s} | " + " | ".join(cells) + " |")
        md.append("")
    if compare:
        md += [f"### {compare['scene']} against the shadowed reference", "",
               f"RMSE {compare['rmse']:.3e}, relMSE {compare['relmse']:.3e}, max {compare['max']:.4f}; "
               f"over the pixels where the reference exceeds 0.05: median relative difference "
               f"{compare['median_rel']:.2e}, 99th percentile {compare['p99_rel']:.2e}.", ""]
    if vmax is not None:
        md += [f"False-colour |x − ref| of the 16-sample shadowed renders: `error_16.png` "
               f"(inferno, logarithmic, {vmax * 1e-3:.3g} … {vmax:.3g}; darker is smaller).", ""]
    return "\n".join(md) + "\n"


def default_targets(rows):
    """Two RMSE values that both uniform's and analytic's shadowed curves reach."""
    def span(s):
        e = [r["rmse"] for r in rows if r["strategy"] == s and r["shadows"] and r["rmse"] > 0]
        return (min(e), max(e)) if e else None
    a, b = span("uniform"), span("analytic")
    if not a or not b:
        return []
    lo, hi = max(a[0], b[0]), min(a[1], b[1])
    if lo >= hi:
        return []
    return [float(f"{math.exp(math.log(lo) + f * (math.log(hi) - math.log(lo))):.2g}") for f in (0.25, 0.75)]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--glanz", default=str(ROOT / "build" / "glanz"),
                    help="unused: renders run in this process through the glanz module "
                                                      "(PYTHONPATH, else build/python)")
    ap.add_argument("--scene", required=True)
    ap.add_argument("--light", type=int, required=True, help="index of the area light in the scene's lights")
    ap.add_argument("--strategies", default=",".join(STRATEGIES))
    ap.add_argument("--samples", default="1,4,16,64")
    ap.add_argument("--out", default=None, help="default: area/<scene> in the current directory")
    ap.add_argument("--threads", type=int, default=None, help="render threads (default: all cores)")
    ap.add_argument("--ref-samples", type=int, default=1024, help="sobol samples in each reference half")
    ap.add_argument("--targets", default=None, help="RMSE values for the time-to-error table (default: two "
                                                     "inside the range both uniform and analytic reach)")
    ap.add_argument("--compare", default=None, help="another scene (e.g. the point-light limit) to compare "
                                                     "with the shadowed reference")
    ap.add_argument("--cache", default=str(ROOT / "build" / "area-cache"))
    ap.add_argument("--error-pngs", action="store_true", help="also write each strategy's error image at full "
                                                              "resolution, error_16_<strategy>.png")
    args = ap.parse_args()
    args.strategies = [s for s in args.strategies.split(",") if s]
    args.samples = [int(s) for s in args.samples.split(",") if s]
    args.glanz_id = hashlib.sha256(Path(glanz.__file__).read_bytes()).hexdigest()
    args.cache = Path(args.cache)
    args.cache.mkdir(parents=True, exist_ok=True)
    out = Path(args.out) if args.out else Path.cwd() / "area" / Path(args.scene).stem
    out.mkdir(parents=True, exist_ok=True)

    scene_text = Path(args.scene).read_text()
    scene = json.loads(scene_text)
    if not (0 <= args.light < len(scene["lights"])) or scene["lights"][args.light].get("type") not in AREA_TYPES:
        sys.exit(f"{args.scene}: lights[{args.light}] is not an area light")
    base_sets = ["image.spp=1"]
    n = args.light

    print(f"{args.scene}: references", flush=True)
    ref, ref_rmse = shadowed_reference(args, scene_text, base_sets)
    ref_unshadowed = cached_render(args, scene_text,
                                   base_sets + [f"lights.{n}.sampling=analytic", f"lights.{n}.shadows=false"],
                                   "analytic-unshadowed")
    plt.imsave(str(out / "reference.png"), to_srgb(ref))
    print(f"  reference RMSE (estimated from its halves) {ref_rmse:.2e}", flush=True)

    rows, images = sweep(args, base_sets, ref, ref_unshadowed)
    compare = None
    if args.compare:
        c = glanz.render(load(args.compare, base_sets), threads=args.threads or 0).image
        compare = dict(scene=Path(args.compare).name, **errors(c, ref))
        lit = ref > 0.05
        rel = np.abs(c - ref)[lit] / ref[lit]
        compare.update(median_rel=float(np.median(rel)), p99_rel=float(np.percentile(rel, 99)))
        plt.imsave(str(out / "compare.png"), to_srgb(c))

    write_csv(rows, out / "results.csv")
    plot(args, rows, out / "error_vs_time.png", f"{Path(args.scene).name}: error against render time")
    vmax = error_images(args, images, ref, out / "error_16.png")
    targets = [float(t) for t in args.targets.split(",")] if args.targets else default_targets(rows)
    md = markdown(args, rows, ref_rmse, targets, compare, vmax, scene.get("description", ""))
    (out / "summary.md").write_text(md)
    print(md)


if __name__ == "__main__":
    main()
