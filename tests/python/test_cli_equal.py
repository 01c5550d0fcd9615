"""glanz.render of every shipped scene is the CLI's image, bit for bit."""
import re

import numpy as np
import pytest

import glanz
from conftest import ROOT, cli_render, read_channels, shipped_scenes


def undated(exr):
    out, n = re.subn(rb"capDate\x00string\x00....\d{4}:\d\d:\d\d \d\d:\d\d:\d\d", b"capDate", exr, count=1, flags=re.S)
    assert n == 1
    return out


@pytest.mark.parametrize("scene", shipped_scenes(), ids=str)
def test_shipped_scene_equals_cli(scene, tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)  # the scene's label (in the EXR header) is the path as given, as the CLI's
    cli = tmp_path / "cli.exr"
    stats = cli_render(scene, cli)
    r = glanz.render(glanz.Scene.load(str(scene)))
    assert r.image.shape == (stats["height"], stats["width"], 3) and r.image.dtype == np.float32
    np.testing.assert_array_equal(r.image, read_channels(cli, "RGB", tmp_path))
    # The writer is the CLI's: the same bytes, AOV layers and header included,
    # but for the time of writing (capDate, which OpenImageIO adds).
    r.save(str(tmp_path / "py.exr"))
    assert undated((tmp_path / "py.exr").read_bytes()) == undated(cli.read_bytes())
    for key in ("rays", "triangles", "width", "height", "spp", "vertex_evaluations", "highlights", "film_bytes",
                "warnings"):
        assert r.stats[key] == stats[key], key
