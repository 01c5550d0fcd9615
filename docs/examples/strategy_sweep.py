"""RMSE against light samples for the five area-light strategies on one scene.
    PYTHONPATH=build/python python3 docs/examples/strategy_sweep.py [OUT.png [WIDTH]]"""
import sys
import matplotlib
import numpy as np
import glanz

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

out, width = (sys.argv[1:] + ["strategy_sweep.png"])[0], int((sys.argv[2:] + ["160"])[0])
scene = glanz.Scene.load("scenes/area/occluder.json")
for key, value in [("image.width", width), ("image.height", width * 3 // 4), ("image.spp", 1)]:
    scene.set(key, value)
ref = scene.copy()
ref.set("lights.1.sampling", "sobol")
ref.set("lights.1.samples", 1024)
ref = glanz.render(ref, seed=1).image  # another seed: independent of the runs it judges
for strategy in ["uniform", "stratified", "solid-angle", "sobol", "analytic"]:
    scene.set("lights.1.sampling", strategy)
    samples, rmse = [1, 4, 16, 64], []
    for n in samples:
        scene.set("lights.1.samples", n)
        rmse.append(np.sqrt(np.mean((glanz.render(scene).image - ref) ** 2)))
    plt.loglog(samples, rmse, "o-", label=strategy)
plt.xlabel("light samples per shading point")
plt.ylabel("RMSE against sobol, 1024 samples")
plt.legend()
plt.savefig(out, dpi=100)
