"""seed=: seed 0 is the CLI's default image; other seeds are independent
estimates of the same image."""
import numpy as np

import glanz
from conftest import ROOT, cli_render, read_channels

OCCLUDER = "scenes/area/occluder.json"
K = 16  # seeds


def test_seed_zero_is_the_default(tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)
    sets = ["image.width=64", "image.height=48", "image.spp=4", "lights.1.sampling=uniform"]
    cli_render(OCCLUDER, tmp_path / "cli.exr", sets)
    s = glanz.Scene.load(OCCLUDER)
    for x in sets:
        s.set(*x.split("="))
    a = glanz.render(s, seed=0)
    np.testing.assert_array_equal(a.image, read_channels(tmp_path / "cli.exr", "RGB", tmp_path))
    np.testing.assert_array_equal(a.image, glanz.render(s).image)
    cli_render(OCCLUDER, tmp_path / "cli7.exr", sets, ["--seed", "7"])
    np.testing.assert_array_equal(glanz.render(s, seed=7).image, read_channels(tmp_path / "cli7.exr", "RGB", tmp_path))
    assert s.json["image"].get("seed") is None  # seed= sets it for that render only


def test_seeds_converge_to_the_exact_image(monkeypatch):
    monkeypatch.chdir(ROOT)
    s = glanz.Scene.load(OCCLUDER)
    s.set("image.width", 64)
    s.set("image.height", 48)
    s.set("image.spp", 1)  # pixel centres: the seeds change the light samples alone
    s.set("lights.1.shadows", False)  # so that "analytic" is the exact integral
    s.set("lights.1.samples", 4)
    exact = s.copy()
    exact.set("lights.1.sampling", "analytic")
    ref = glanz.render(exact).image.astype(np.float64)
    s.set("lights.1.sampling", "uniform")  # unbiased: each seed's image has mean ref
    imgs = np.stack([glanz.render(s, seed=k + 1).image.astype(np.float64) for k in range(K)])
    assert not np.array_equal(imgs[0], imgs[1])
    lit = ref.mean(axis=2) > 1e-3
    assert lit.mean() > 0.3

    # The per-seed means over the lit pixels are K independent draws with the
    # mean of ref: a t-test with K - 1 = 15 degrees of freedom, |t| < 5
    # (two-sided p = 1.6e-4, so a correct renderer fails 1 time in 6000).
    m = imgs[:, lit].mean(axis=(1, 2))
    t = (m.mean() - ref[lit].mean()) / (m.std(ddof=1) / np.sqrt(K))
    assert abs(t) < 5, t

    # Independent seeds: the mean of K images has 1/K of one image's MSE.
    # Over ~2000 lit pixels the ratio's relative spread is a few per cent;
    # [0.7, 1.4] is many sigma wide, and 1/K is far outside it.
    mse1 = np.mean([(imgs[k][lit] - ref[lit]) ** 2 for k in range(K)])
    mse_k = np.mean((imgs.mean(axis=0)[lit] - ref[lit]) ** 2)
    assert mse1 > 0
    assert 0.7 < mse_k * K / mse1 < 1.4, mse_k * K / mse1
