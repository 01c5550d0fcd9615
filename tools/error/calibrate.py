#!/usr/bin/python3
"""The error estimate against the true error.

    tools/error/calibrate.py --scene scenes/area/occluder.json --light 1 [--samples 4,16,64] [--out FILE.csv]

Renders the scene at spp 1 with the `error` AOV for every strategy and
sample count and compares the estimated relative RMSE (--stats
error.relative_rmse) with the true one (both as mean squares over --seeds), RMSE(image − reference) / mean of
the reference over all pixels and channels. The reference is the area
experiment's (tools/area/experiment.py): sobol, 2 × --ref-samples, in two
halves of seeds 1 and 2, cached in build/area-cache; its own RMSE (from
the halves) is subtracted from the measured MSE.

    tools/error/calibrate.py --scene scenes/area/area_peer.json --light 0 --target 0.01 \\
        --fixed 64,128,256 --cap 512

times `--target-error` (lights.N.samples = --cap, the upper bound) against
fixed sample counts, --repeats times each, in one run.
"""
import argparse
import hashlib
import json
import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
sys.path.insert(0, str(ROOT / "tools" / "area"))
from glanz_py import glanz, load  # noqa: E402
import experiment  # noqa: E402
from strategies import strategy_sets  # noqa: E402

STRATEGIES = ["uniform", "stratified", "solid-angle", "sobol", "analytic", "adaptive", "adaptive-unbiased"]


def true_relative(img, ref, ref_mse):
    d = img.astype(np.float64) - ref.astype(np.float64)
    mse = max(float(np.mean(d * d)) - ref_mse, 0.0)
    return math.sqrt(mse) / float(np.mean(ref.astype(np.float64))), math.sqrt(float(np.mean(d * d)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", required=True)
    ap.add_argument("--light", type=int, required=True)
    ap.add_argument("--strategies", default=",".join(STRATEGIES))
    ap.add_argument("--samples", default="4,16,64")
    ap.add_argument("--ref-samples", type=int, default=1024)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--cache", default=str(ROOT / "build" / "area-cache"))
    ap.add_argument("--out", default=None, help="CSV of every row")
    ap.add_argument("--target", type=float, default=None, help="time --target-error against --fixed")
    ap.add_argument("--fixed", default="64,128,256")
    ap.add_argument("--cap", type=int, default=512)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--seeds", default="0", help="seeds of the judged renders (not 1 or 2, the reference's): "
                                                 "the MSEs, estimated and true, are averaged over them")
    args = ap.parse_args()
    args.glanz_id = hashlib.sha256(Path(glanz.__file__).read_bytes()).hexdigest()
    args.cache = Path(args.cache)
    args.cache.mkdir(parents=True, exist_ok=True)
    n = args.light
    scene_text = Path(args.scene).read_text()
    base = ["image.spp=1"]
    ref, ref_rmse = experiment.shadowed_reference(args, scene_text, base)
    ref_mse = ref_rmse ** 2
    name = Path(args.scene).name
    print(f"{name}: reference RMSE {ref_rmse:.2e}, mean {float(np.mean(ref)):.4g}", flush=True)
    rows = []
    if args.target is None:
        for s in args.strategies.split(","):
            for N in [int(x) for x in args.samples.split(",")]:
                sets = [f"{k}={json.dumps(v)}" for k, v in strategy_sets(n, s)]
                sc = load(args.scene, base + sets + [f"lights.{n}.samples={N}", 'output.aovs=["error"]'])
                est2, true2 = [], []
                for seed in [int(x) for x in args.seeds.split(",")]:
                    r = glanz.render(sc, threads=args.threads, seed=seed)
                    est2.append(r.stats["error"]["relative_rmse"] ** 2)
                    true2.append(true_relative(r.image, ref, ref_mse)[0] ** 2)
                est, true = math.sqrt(statistics.mean(est2)), math.sqrt(statistics.mean(true2))
                ratio = est / true if true > 0 else math.nan
                rows.append((name, s, N, est, true, ratio))
                print(f"| {name} | {s} | {N} | {est:.4f} | {true:.4f} | {ratio:.3f} |", flush=True)
    else:
        runs = [("target", None)] + [("fixed", int(x)) for x in args.fixed.split(",")]
        times = {k: [] for k in runs}
        results = {}
        for rep in range(args.repeats):
            for kind, N in runs:
                if kind == "target":
                    sc = load(args.scene, base + [f"lights.{n}.samples={args.cap}",
                                                  f"image.target_error={args.target}"])
                else:
                    sc = load(args.scene, base + [f"lights.{n}.samples={N}"])
                t0 = time.perf_counter()
                r = glanz.render(sc, threads=args.threads)
                times[(kind, N)].append(time.perf_counter() - t0)
                true, _ = true_relative(r.image, ref, ref_mse)
                est = r.stats["error"]["relative_rmse"] if "error" in r.stats else math.nan
                rounds = len(r.stats["batches"]["rounds"]) if "batches" in r.stats else 0
                results[(kind, N)] = (true, est, rounds, r.stats["rays"]["shadow"])
        for k in runs:
            true, est, rounds, shadow = results[k]
            print(f"| {k[0]} {k[1] or args.cap} | {true:.4f} | {est:.4f} | {rounds} | {shadow} | "
                  f"{statistics.median(times[k]):.2f} ({', '.join(f'{t:.2f}' for t in times[k])}) |", flush=True)
    if args.out:
        with open(args.out, "a") as f:
            for r in rows:
                f.write(",".join(str(x) for x in r) + "\n")


if __name__ == "__main__":
    main()
