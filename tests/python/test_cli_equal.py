"""glanz.render of every shipped scene is the CLI's image, bit for bit."""
import re
import subprocess

import numpy as np
import pytest

import glanz
from conftest import ROOT, cli_render, read_channels, shipped_scenes


def header(exr):
    """The EXR's attributes but for those of the moment of writing: the date
    and the stats (times) that a part records."""
    info = subprocess.run(["oiiotool", "--info", "-v", str(exr)], check=True, capture_output=True, text=True).stdout
    lines = info.splitlines()[1:]  # after "Reading FILE"
    lines[0] = lines[0][len(str(exr)):]  # "FILE : W x H, N channel, float openexr"
    return [line for line in lines if not re.match(r"\s*(DateTime|capDate|glanz:stats|glanz:options):", line)]


@pytest.mark.parametrize("scene", shipped_scenes(), ids=str)
def test_shipped_scene_equals_cli(scene, tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)  # the scene's label (in the EXR header) is the path as given, as the CLI's
    cli = tmp_path / "cli.exr"
    stats = cli_render(scene, cli)
    r = glanz.render(glanz.Scene.load(str(scene)))
    assert r.image.shape == (stats["height"], stats["width"], 3) and r.image.dtype == np.float32
    np.testing.assert_array_equal(r.image, read_channels(cli, "RGB", tmp_path))
    # The writer is the CLI's: every channel equal (idiff, exact), and the
    # header but for what belongs to the moment of writing and to the CLI's
    # options (glanz:options, glanz:stats).
    r.save(str(tmp_path / "py.exr"))
    assert subprocess.run(["idiff", "-q", "-a", "-fail", "0", "-warn", "0", str(tmp_path / "py.exr"), str(cli)]).returncode == 0
    assert header(tmp_path / "py.exr") == header(cli)
    for key in ("rays", "triangles", "width", "height", "spp", "vertex_evaluations", "highlights", "warnings"):
        assert r.stats[key] == stats[key], key
    # and the film holds what an 8-bit save shows beside it (test_render.py)
