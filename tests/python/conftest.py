"""Shared helpers of the Python module's tests: the CLI as the reference.

The module is imported from build/python (PYTHONPATH, set by ctest); the CLI
is $GLANZ_EXE (default build/glanz). Run from the source tree.
"""
import json
import os
import subprocess
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
GLANZ_EXE = os.environ.get("GLANZ_EXE", str(ROOT / "build" / "glanz"))


def cli_render(scene, out, sets=(), extra=()):
    """`glanz render` with --set overrides; returns the --stats JSON."""
    stats = Path(out).with_suffix(".stats.json")
    cmd = [GLANZ_EXE, "render", str(scene), "-o", str(out), "--quiet", "--stats", str(stats), *extra]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True)
    return json.loads(stats.read_text())


def read_channels(exr, channels, tmp):
    """Channels of an EXR as an (H, W, len(channels)) float32 array, row 0 at
    the top, converted by OpenImageIO's own tool to FITS (raw big-endian
    float after text headers): independent of the module under test, and exact."""
    fits = Path(tmp) / "channels.fits"
    subprocess.run(["oiiotool", str(exr), "--ch", ",".join(channels), "-d", "float", "-o", str(fits)], check=True)
    data = fits.read_bytes()
    cards = {}
    for k in range(0, len(data), 80):  # 80-character "KEY     = value" cards, up to END
        card = data[k:k + 80].decode("ascii", "replace")
        if card.startswith("END"):
            break
        if card[8:10] == "= ":
            cards[card[:8].strip()] = card[10:].split("/")[0].strip()
    assert cards["BITPIX"] == "-32" and cards["NAXIS1"] == str(len(channels))
    w, h = int(cards["NAXIS2"]), int(cards["NAXIS3"])
    # The pixels end the file, channels interleaved, the bottom row first.
    n = w * h * len(channels)
    img = np.frombuffer(data, dtype=">f4", count=n, offset=len(data) - 4 * n)
    return img.reshape(h, w, len(channels))[::-1].astype(np.float32)


def shipped_scenes():
    return sorted(p.relative_to(ROOT) for p in list(ROOT.glob("scenes/*.json")) + list(ROOT.glob("scenes/*/*.json")))
