#!/usr/bin/python3
"""Time to a relative RMSE: how long `glanz render … -o out.png` takes, start-up
and output included, until an area light's image is within a target of the
truth. For docs/experiments/area.md and docs/performance.md.

    tools/area/time_to_error.py --build after=build --build before=OTHER/build \\
        --scene scenes/area/area_peer.json:0:0.01 --scene scenes/area/occluder.json:1:0.01

For each scene (FILE:LIGHT:TARGET, or FILE:LIGHT:T1,T2,… for several
targets from one curve), build and strategy it renders at spp 1 (pixel
centres) with N = 8, 16, 32, … light samples (from --min-samples) until the relative RMSE (RMSE
over all pixels and channels, divided by the reference's mean) is below
0.8 × the smallest TARGET, times each N as the median of --repeats (3) wall times of the CLI (PNG
output, all cores unless --threads), and interpolates the time at each TARGET
on the log-log curve. At each N every build and strategy runs before any
runs the next N. The image for the error comes from the build's Python
module (the same image: renders are deterministic). The reference is sobol
with --ref-samples samples, cached in build/area-cache/ by the scene file's
and the settings' hash.

A build without the adaptive estimator (older binaries) is told by the
`adaptive` key being refused: its `analytic` is then the plain one and it
has no `adaptive`.
"""
import argparse
import hashlib
import json
import math
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from strategies import ADAPTIVE, strategy_sets  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
STRATEGIES = ["stratified", "sobol", "analytic", "adaptive"]

RENDER = """
import sys, json, numpy as np
sys.path.insert(0, sys.argv[1])
import glanz
s = glanz.Scene.load(sys.argv[2])
for k, v in json.loads(sys.argv[3]):
    s.set(k, v)
np.save(sys.argv[4], np.asarray(glanz.render(s).image, dtype=np.float64)[..., :3])
"""


def image(build, scene, sets, out, quiet=False):
    """The build's image of `scene` with `sets` [(key, value)], as float64 RGB."""
    subprocess.run([sys.executable, "-c", RENDER, str(Path(build) / "python"), str(scene), json.dumps(sets), str(out)],
                   check=True, stderr=subprocess.DEVNULL if quiet else None)
    return np.load(out)


def wall(build, scene, sets, out_png, threads, repeats):
    cmd = [str(Path(build) / "glanz"), "render", str(scene), "-o", str(out_png), "--quiet"]
    if threads:
        cmd += ["--threads", str(threads)]
    for k, v in sets:
        cmd += ["--set", f"{k}={json.dumps(v)}"]
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        subprocess.run(cmd, check=True)
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def knows_adaptive(build, scene, light, tmp):
    try:
        image(build, scene, [("image.width", 4), ("image.height", 4), (f"lights.{light}.adaptive", False)], tmp, quiet=True)
        return True
    except subprocess.CalledProcessError:
        return False


def time_at(points, target):
    """Log-log interpolation of the time at which the error reaches target."""
    if points and points[0][2] <= target:
        return points[0][1]
    for (_, t0, e0), (_, t1, e1) in zip(points, points[1:]):
        if e0 >= target >= e1 and e0 > e1:
            f = math.log(e0 / target) / math.log(e0 / e1)
            return math.exp(math.log(t0) + f * math.log(t1 / t0))
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", action="append", required=True, help="NAME=DIR, a build directory (glanz, python/)")
    ap.add_argument("--scene", action="append", required=True, help="FILE:LIGHT:TARGET[,TARGET…]")
    ap.add_argument("--strategies", default=",".join(STRATEGIES))
    ap.add_argument("--min-samples", type=int, default=8,
                    help="the first N (a power of two); a target met at it is timed there, an upper bound")
    ap.add_argument("--max-samples", type=int, default=512)
    ap.add_argument("--ref-samples", type=int, default=4096)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--repeats", type=int, default=3, help="wall times per N, of which the median counts")
    args = ap.parse_args()
    if args.min_samples < 1:
        ap.error("--min-samples must be at least 1")
    if args.repeats < 1:
        ap.error("--repeats must be at least 1")
    builds = [b.split("=", 1) for b in args.build]
    reference_build = builds[0][1]
    cache = ROOT / "build" / "area-cache"
    cache.mkdir(parents=True, exist_ok=True)
    tmp = cache / "time_to_error.npy"
    png = cache / "time_to_error.png"

    for spec in args.scene:
        file, light, targets = spec.rsplit(":", 2)
        light, targets = int(light), [float(t) for t in targets.split(",")]
        scene = Path(file).resolve()
        base = [("image.spp", 1)]
        ref_sets = base + [(f"lights.{light}.sampling", "sobol"), (f"lights.{light}.samples", args.ref_samples)]
        key = hashlib.sha256((scene.read_text() + json.dumps(ref_sets)).encode()).hexdigest()[:16]
        ref_file = cache / f"tte-{scene.stem}-{key}.npy"
        if ref_file.exists():
            ref = np.load(ref_file)
        else:
            ref = image(reference_build, scene, ref_sets, ref_file)
        mean = float(np.mean(ref))
        names = " / ".join(f"{100 * t:g} %" for t in targets)
        print(f"## {scene.name}, light {light}, relative RMSE {names}", flush=True)
        print("| build | strategy | " + " | ".join(f"time to {100 * t:g} %" for t in targets) +
              " | N: wall time, relative RMSE |\n| --- | --- | " + "--- | " * len(targets) + "--- |")
        # Every build and strategy at one N before any at the next, so that a
        # drift of the machine's speed falls on all of them alike.
        runs = []
        for name, build in builds:
            adaptive_known = knows_adaptive(build, scene, light, tmp)
            for strategy in args.strategies.split(","):
                if strategy in ADAPTIVE and not adaptive_known:
                    continue
                runs.append({"name": name, "build": build, "strategy": strategy, "known": adaptive_known,
                             "points": [], "done": False})
        n = args.min_samples
        while n <= args.max_samples and not all(r["done"] for r in runs):
            for r in runs:
                if r["done"]:
                    continue
                sets = base + strategy_sets(light, r["strategy"], r["known"]) + [(f"lights.{light}.samples", n)]
                e = math.sqrt(float(np.mean((image(r["build"], scene, sets, tmp) - ref) ** 2))) / mean
                r["points"].append((n, wall(r["build"], scene, sets, png, args.threads, args.repeats), e))
                r["done"] = e < 0.8 * min(targets)
            n *= 2
        for r in runs:
            times = [time_at(r["points"], target) for target in targets]
            cells = " | ".join('%.3f s' % t if t else 'not reached' for t in times)
            curve = ", ".join(f"{n}: {t:.3f} s, {100 * e:.2f} %" for n, t, e in r["points"])
            print(f"| {r['name']} | {r['strategy']} | {cells} | {curve} |", flush=True)
        print()


if __name__ == "__main__":
    main()
