"""The render call: threads, the GIL, Ctrl-C, progress, results, writers."""
import gc
import json
import signal
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import glanz
from conftest import ROOT, cli_render

OCCLUDER = "scenes/area/occluder.json"


@pytest.fixture(autouse=True)
def in_root(monkeypatch):
    monkeypatch.chdir(ROOT)


def long_scene():
    """A render of tens of seconds on 2 cores: 640 × 480 at 16 spp with a 64-sample area light."""
    s = glanz.Scene.load(OCCLUDER)
    s.set("image.width", 640)
    s.set("image.height", 480)
    s.set("image.spp", 16)
    s.set("lights.1.samples", 64)
    return s


def test_threads_give_equal_arrays():
    s = glanz.Scene.load("scenes/area/cornell_area.json")
    s.set("image.width", 96)
    s.set("image.height", 96)
    a, b = glanz.render(s, threads=1), glanz.render(s, threads=2)
    np.testing.assert_array_equal(a.image, b.image)
    assert a.stats["threads"] == 1 and b.stats["threads"] == 2


def test_image_is_the_film_without_a_copy():
    r = glanz.render(glanz.Scene.load("scenes/shading/tessellation.json"))
    a, b = r.image, r.image
    assert np.shares_memory(a, b) and not a.flags.owndata and not a.flags.writeable
    del r
    assert np.isfinite(a).all() and a.max() > 0  # the array keeps the film alive
    r = glanz.render(glanz.Scene.load("scenes/shading/tessellation.json"))
    h, w = r.image.shape[:2]
    assert {k: v.shape for k, v in r.aovs.items()} == {"depth": (h, w), "normal": (h, w, 3), "object": (h, w)} or \
        all(v.shape[:2] == (h, w) for v in r.aovs.values())
    assert r.aovs  # tessellation.json asks for AOVs
    for k, v in r.aovs.items():
        assert v.dtype == np.float32 and v.shape[:2] == (h, w) and v.ndim == (2 if k in ("depth", "object") else 3)


def test_gil_is_released():
    s = glanz.Scene.load(OCCLUDER)
    s.set("image.width", 320)
    s.set("image.height", 240)
    s.set("image.spp", 16)
    ticks, stop = [0], threading.Event()

    def count():
        while not stop.is_set():
            ticks[0] += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    time.sleep(0.05)
    before = ticks[0]
    r = glanz.render(s, threads=1)
    during = ticks[0] - before
    stop.set()
    t.join()
    # Held for the whole render, the GIL would let the counter move by at most
    # a few switch intervals (5 ms each); it ticks every millisecond or so.
    render_s = r.stats["time"]["render"]
    assert render_s > 0.1
    assert during > 0.25 * render_s / 0.002


def test_ctrl_c_stops_the_render():
    s = long_scene()
    total = ((640 + 15) // 16) * ((480 + 15) // 16)
    seen = []

    def interrupt():
        time.sleep(0.5)
        seen.append(time.monotonic())
        signal.pthread_kill(threading.main_thread().ident, signal.SIGINT)

    threading.Thread(target=interrupt).start()
    done = []
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        glanz.render(s, threads=2, progress=lambda d, t: done.append(d))
    stopped = time.monotonic()
    # A hang guard, not a timing: one tile of this scene takes milliseconds,
    # the whole render tens of seconds.
    assert stopped - seen[0] < 5.0
    assert not done or done[-1] < total
    # The module still works after an interrupted render.
    small = glanz.Scene.load("scenes/shading/mach_squares.json")
    glanz.render(small)


def test_progress_callable():
    s = glanz.Scene.load(OCCLUDER)
    s.set("image.width", 200)
    s.set("image.height", 150)
    s.set("image.spp", 16)
    calls, main = [], threading.get_ident()
    r = glanz.render(s, progress=lambda done, total: calls.append((done, total, threading.get_ident())))
    total = ((200 + 15) // 16) * ((150 + 15) // 16)  # 16×16 tiles
    assert calls and calls[-1][:2] == (total, total)
    assert all(c[1] == total and c[2] == main for c in calls)
    assert all(a[0] < b[0] for a, b in zip(calls, calls[1:]))
    assert r.image.shape == (150, 200, 3)

    class Stop(Exception):
        pass

    def fail(done, total):
        raise Stop()

    with pytest.raises(Stop):
        glanz.render(long_scene(), progress=fail)
    glanz.render(s, progress=True)


def test_a_scene_set_while_it_renders_does_not_change_that_render(tmp_path):
    """The render holds its scene: a set from the progress callable (or another
    thread) while the GIL is released changes the next render, not this one."""
    s = glanz.Scene.load(OCCLUDER)
    s.set("image.width", 200)
    s.set("image.height", 150)
    before = glanz.render(s.copy(), threads=1)
    calls = [0]

    def change(done, total):
        calls[0] += 1
        if calls[0] == 1:
            s.set("objects", [])
            s.set("image.width", 8)
            s.set("image.height", 8)
            gc.collect()
            [bytearray(1 << 16) for _ in range(200)]  # reuse what was freed

    for kw in ({}, {"seed": 0}):
        calls[0] = 0
        s = glanz.Scene.load(OCCLUDER)
        s.set("image.width", 200)
        s.set("image.height", 150)
        r = glanz.render(s, threads=1, progress=change, **kw)
        assert calls[0] >= 1 and r.stats["width"] == 200 and r.stats["height"] == 150
        if not kw:
            np.testing.assert_array_equal(r.image, before.image)
        r.save(tmp_path / "during.png")  # with the scene it was rendered from
        assert glanz.render(s).image.shape == (8, 8, 3)


def test_stats_are_the_cli_stats(tmp_path):
    s = glanz.Scene.load(OCCLUDER)
    s.set("image.width", 64)
    s.set("image.height", 48)
    cli = cli_render(OCCLUDER, tmp_path / "a.exr", ["image.width=64", "image.height=48"], ["--threads", "2"])
    r = glanz.render(s, threads=2)
    assert list(r.stats) == list(cli) and list(r.stats["time"]) == list(cli["time"])
    for k in cli:
        if k not in ("time", "mrays_per_s", "film_bytes"):
            assert r.stats[k] == cli[k], k
    # The module's film also holds what an 8-bit save shows: the colour
    # layer twice over, as the CLI's film for an 8-bit output.
    assert r.stats["film_bytes"] == 2 * cli["film_bytes"]
    t = r.stats["time"]
    assert t["write"] == 0 and t["total"] == pytest.approx(t["load"] + t["bvh"] + t["render"])


def test_save_png_and_errors(tmp_path):
    s = glanz.Scene.load("scenes/phong_terms.json")
    s.set("image.width", 80)
    s.set("image.height", 40)
    cli_render("scenes/phong_terms.json", tmp_path / "cli.png", ["image.width=80", "image.height=40"])
    r = glanz.render(s)
    r.save(str(tmp_path / "py.png"))
    assert (tmp_path / "py.png").read_bytes() == (tmp_path / "cli.png").read_bytes()
    with pytest.raises(glanz.InputError):
        r.save(str(tmp_path / "x.bmp"))
    with pytest.raises(glanz.InputError):
        r.save(str(tmp_path / "no_dir" / "x.exr"))
    assert sorted(p.name for p in tmp_path.iterdir() if p.suffix in (".png", ".exr")) == ["cli.png", "py.png"]
    # As `glanz render -o`: no save replaces a file the scene reads.
    (tmp_path / "textured.json").write_text(json.dumps({
        "camera": {"eye": [0, 0, 3], "target": [0, 0, 0]}, "image": {"width": 8, "height": 6},
        "materials": {"t": {"diffuse_texture": "py.png"}},
        "objects": [{"shape": "quad", "corner": [-1, -1, 0], "edge1": [2, 0, 0], "edge2": [0, 2, 0], "material": "t"}],
        "lights": [{"type": "ambient", "intensity": 1}]}))
    texture = (tmp_path / "py.png").read_bytes()
    textured = glanz.render(glanz.Scene.load(str(tmp_path / "textured.json")))
    with pytest.raises(glanz.InputError) as e:
        textured.save(str(tmp_path / "py.png"))
    assert "is the texture file " + str(tmp_path / "py.png") + " that the scene reads" in str(e.value)
    assert (tmp_path / "py.png").read_bytes() == texture
    with pytest.raises(glanz.InputError) as e:
        glanz.render(s, spp=3)
    assert e.value.path == "image.spp"
    with pytest.raises(ValueError):
        glanz.render(s, threads=-1)


def test_target_error_renders_in_rounds_and_bad_values_raise():
    # A small area-light render: the target is reached in rounds, and the
    # stats' final estimate is below it (the stop rule), as in the CLI.
    s = glanz.Scene.load(OCCLUDER)
    s.set("image.width", 64)
    s.set("image.height", 48)
    calls = []
    r = glanz.render(s, target_error=0.05, progress=lambda done, total: calls.append((done, total)))
    # Progress spans every round, in tiles of one image: rising, and the
    # total only at the end.
    tiles = ((64 + 15) // 16) * ((48 + 15) // 16)
    assert calls and calls[-1] == (tiles, tiles)
    assert all(t == tiles for _, t in calls)
    assert all(a[0] < b[0] for a, b in zip(calls, calls[1:]))
    assert all(d < tiles for d, _ in calls[:-1])
    est = r.stats["error"]["relative_rmse"]
    rounds = r.stats["batches"]["rounds"]
    assert len(rounds) >= 1
    assert rounds[-1]["error"]["relative_rmse"] == est
    assert 0 < est < 0.05
    # The scene itself is unchanged by the call.
    assert "target_error" not in s.json.get("image", {})
    for bad in (0.0, -1.0, float("nan"), 2.0):
        with pytest.raises(glanz.InputError) as e:
            glanz.render(s, target_error=bad)
        assert e.value.path == "image.target_error"
    # What the render would refuse, set refuses at once, as `glanz info`
    # does, and the scene stays as it was.
    s.set("image.target_error", 0.1)
    with pytest.raises(glanz.InputError) as e:
        s.set("color", "spectral")
    assert "image.target_error: not supported in spectral mode" in str(e.value)
    assert e.value.path == "image.target_error" and e.value.file == OCCLUDER
    assert "color" not in s.json


GLTF_CAMERAS = Path("/usr/share/assimp/models/glTF2/cameras/Cameras.gltf")


@pytest.mark.skipif(not GLTF_CAMERAS.exists(), reason="assimp-testmodels is not installed")
def test_a_gltf_file_loads_as_the_scene_the_cli_makes_of_it(tmp_path):
    # A glTF file given as the scene: its meshes, first camera and lights,
    # as `glanz render FILE.gltf` reads it (docs/gltf.md).
    sets = ["image.width=32", "image.height=24"]
    cli_render(GLTF_CAMERAS, tmp_path / "cli.png", sets)
    s = glanz.Scene.load(str(GLTF_CAMERAS))
    for kv in sets:
        k, v = kv.split("=")
        s.set(k, int(v))
    glanz.render(s).save(str(tmp_path / "py.png"))
    assert (tmp_path / "py.png").read_bytes() == (tmp_path / "cli.png").read_bytes()
