"""The experiments' access to the glanz Python module (build/python, or
wherever PYTHONPATH finds it).

    import sys; sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    from glanz_py import glanz, load, channels, timed
"""
import statistics
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
try:
    import glanz
except ImportError:
    sys.path.insert(0, str(ROOT / "build" / "python"))
    import glanz  # noqa: E402


def load(scene, sets=()):
    """A scene file with --set style "KEY=VALUE" overrides."""
    s = glanz.Scene.load(str(scene))
    for a in sets:
        key, _, value = a.partition("=")
        s.set(key, value)
    return s


def channels(result):
    """The film as the EXR's channels: R, G, B and the AOV layers."""
    ch = {c: result.image[:, :, i] for i, c in enumerate("RGB")}
    names = {"depth": ["Z"], "object": ["id"], "normal": list("XYZ"), "position": list("XYZ")}
    for layer, a in result.aovs.items():
        for i, c in enumerate(names.get(layer, list("RGB"))):
            ch[f"{layer}.{c}"] = a if a.ndim == 2 else a[:, :, i]
    return ch


def timed(scene, repeats, **kw):
    """Renders `repeats` times; the last result, and the min and median of
    the stats' render time (no process start-up, no load, no write)."""
    times = []
    for _ in range(repeats):
        r = glanz.render(scene, **kw)
        times.append(r.stats["time"]["render"])
    return r, min(times), statistics.median(times)
