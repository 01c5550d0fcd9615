"""Scenes from files, dicts and JSON text; set() as --set; InputError."""
import json

import numpy as np
import pytest

import glanz
from conftest import ROOT, cli_render, read_channels

OCCLUDER = "scenes/area/occluder.json"


@pytest.fixture(autouse=True)
def in_root(monkeypatch):
    monkeypatch.chdir(ROOT)


def small(s):
    s.set("image.width", 48)
    s.set("image.height", 36)
    return s


def test_dict_and_text_scene_equal_the_file():
    # mach_sphere reads no files; tessellation has AOVs; ies_room reads .ies files relative to its folder.
    for path in ("scenes/shading/tessellation.json", "scenes/ies_room.json"):
        ref = glanz.render(glanz.Scene.load(path))
        d = json.loads((ROOT / path).read_text())
        for s in (glanz.Scene(d, base=str((ROOT / path).parent)),
                  glanz.Scene(json.dumps(d), base=str((ROOT / path).parent))):
            r = glanz.render(s)
            np.testing.assert_array_equal(r.image, ref.image)
            assert r.aovs.keys() == ref.aovs.keys()
            for k in r.aovs:
                np.testing.assert_array_equal(r.aovs[k], ref.aovs[k])


def test_dict_paths_resolve_against_the_cwd(monkeypatch):
    d = json.loads((ROOT / "scenes/ies_room.json").read_text())
    with pytest.raises(glanz.InputError):  # its .ies files are beside it, not in the root
        glanz.Scene(d)
    monkeypatch.chdir(ROOT / "scenes")
    glanz.Scene(d)


def test_set_every_kind_of_value():
    s = glanz.Scene.load(OCCLUDER)
    s.set("image.width", 320)                       # a number
    s.set("image.height", "200")                    # a string parsed as --set's VALUE: JSON
    s.set("lights.1.shadows", False)                # a bool
    s.set("lights.1.sampling", "sobol")             # a plain string (not JSON)
    s.set("image.background", [0.1, 0.2, 0.3])      # a list
    s.set("materials.extra", {"diffuse": 0.5})      # an object, a new key
    s.set("lights.1.samples", np.int64(9))          # a NumPy scalar
    j = s.json
    assert j["image"]["width"] == 320 and j["image"]["height"] == 200
    assert j["lights"][1]["shadows"] is False and j["lights"][1]["sampling"] == "sobol"
    assert j["image"]["background"] == [0.1, 0.2, 0.3] and j["materials"]["extra"] == {"diffuse": 0.5}
    assert j["lights"][1]["samples"] == 9
    info = glanz.info(s)
    assert info["image"]["width"] == 320 and info["image"]["height"] == 200
    assert info["lights"]["area_samples"] == 9
    # Stratified takes 10 samples as a 4 × 4 grid: 16 a shading point.
    s.set("lights.1.sampling", "stratified")
    s.set("lights.1.samples", 10)
    info = glanz.info(s)
    assert info["lights"]["area_samples"] == 16 and info["area_lights"][0]["grid"] == 4
    # The string form of spectral mode has the default white balance.
    s.set("color", "spectral")
    assert glanz.info(s)["color"]["white_balance"] == "none"


def test_set_renders_as_cli_set(tmp_path):
    sets = ["image.width=64", "image.height=40", "lights.1.sampling=stratified", "lights.1.samples=16",
            "materials.floor.diffuse=[0.2,0.7,0.1]"]
    stats = cli_render(OCCLUDER, tmp_path / "cli.exr", sets)
    s = glanz.Scene.load(OCCLUDER)
    s.set("image.width", 64)
    s.set("image.height", 40)
    s.set("lights.1.sampling", "stratified")
    s.set("lights.1.samples", 16)
    s.set("materials.floor.diffuse", [0.2, 0.7, 0.1])
    r = glanz.render(s)
    np.testing.assert_array_equal(r.image, read_channels(tmp_path / "cli.exr", "RGB", tmp_path))
    assert r.stats["rays"] == stats["rays"]


def test_copy_is_independent():
    s = glanz.Scene.load(OCCLUDER)
    s2 = s.copy()
    s2.set("image.width", 32)
    assert s.json["image"]["width"] != 32 and s2.json["image"]["width"] == 32


@pytest.mark.parametrize("path, value, where, words", [
    ("lights.9.sampling", "sobol", "lights.9.sampling", "no index 9"),   # an index past the end (no append)
    ("lights.3.type", "point", "lights.3.type", "no index 3"),           # past the end (index 2 would append)
    ("image.width.x", 3, "image.width.x", "no member"),                   # a member of a number
    ("lights.one", 3, "lights.one", "not an index"),
    ("image..width", 3, "image..width", "empty component"),
    ("lights.1.sampling", "bogus", "lights[1].sampling", "must be one of"),  # values: the loader's path
    ("image.width", -5, "image.width", "must be"),
    ("image.width", 1.5, "image.width", ""),
    ("image.spp", 3, "image.spp", "square"),
    ("image.colour", 1, "image.colour", "unknown key"),
    ("image.width", float("nan"), "image.width", "not JSON"),
    ("image.width", object(), "image.width", "not JSON"),
    ("lights.1.sampling", "\udc80", "lights.1.sampling", "not JSON"),    # a lone surrogate: no UTF-8
    ("image.width\0x", 1, "image.width\\0x", "U+0000"),                 # shown, not cut at the NUL
    ("output.aovs", ["window_depth"], "camera", "needs camera.near"),     # a check of the whole scene
])
def test_bad_set_raises_input_error(path, value, where, words):
    s = glanz.Scene.load(OCCLUDER)
    before = s.json
    with pytest.raises(glanz.InputError) as e:
        s.set(path, value)
    assert isinstance(e.value, ValueError)
    assert e.value.path == where, str(e.value)
    assert e.value.file == OCCLUDER
    assert words in str(e.value)
    assert s.json == before  # the scene is as it was
    glanz.render(small(s))


def test_bad_scene_file_and_dict():
    with pytest.raises(glanz.InputError) as e:
        glanz.Scene.load("scenes/no_such.json")
    assert "no_such.json" in str(e.value)
    with pytest.raises(glanz.InputError) as e:
        glanz.Scene({"lights": [{"type": "spot", "position": [0, 1, 0], "direction": [0, -1, 0], "cutoff": 120}]})
    assert e.value.file == "<dict>" and e.value.path == "lights[0].cutoff"
    assert str(e.value).startswith("<dict>: lights[0].cutoff: must be in (0, 90]")
    with pytest.raises(glanz.InputError) as e:
        glanz.Scene('{"image": {"width": 0}}')
    assert e.value.file == "<string>" and e.value.path == "image.width"
    with pytest.raises(TypeError):
        glanz.Scene(3)
    # Errors of the whole text or file name it as .file too.
    for src, label, words in (("{", "<string>", "invalid JSON"), ("\udc80", "<string>", "not JSON"),
                              ({"a": float("nan")}, "<dict>", "not JSON"), ({"a": {1}}, "<dict>", "a set has no JSON form")):
        with pytest.raises(glanz.InputError) as e:
            glanz.Scene(src)
        assert e.value.file == label and words in str(e.value), (src, e.value.file, str(e.value))
    with pytest.raises(glanz.InputError) as e:
        glanz.Scene.load("scenes/no_such.json")
    assert e.value.file == "scenes/no_such.json"
    with pytest.raises(ValueError, match="base is empty"):
        glanz.Scene({}, base="")


def test_errors_inside_a_named_file_name_its_field(tmp_path):
    # A mesh or glTF file's own problem is at the field that names it; a
    # glTF file given as the scene has no such field: the file alone.
    for scene, path, kind in (({"objects": [{"shape": "mesh", "file": "none.obj"}]}, "objects[0].file", "mesh"),
                              ({"camera": {"gltf": "none.gltf"}}, "camera.gltf", "glTF"),
                              ({"lights": [{"type": "gltf", "file": "none.gltf"}]}, "lights[0].file", "glTF")):
        with pytest.raises(glanz.InputError) as e:
            glanz.Scene(scene, base=str(tmp_path))
        assert e.value.file == "<dict>" and e.value.path == path, str(e.value)
        assert str(e.value).startswith("<dict>: " + path + ": " + kind + " file not found: ")
    bad = tmp_path / "bad.gltf"
    bad.write_text('{"asset": {"version": "2.0"}, "nodes": [{"mesh": 5}], "scenes": [{"nodes": [0]}]}')
    with pytest.raises(glanz.InputError) as e:
        glanz.Scene.load(str(bad))
    assert e.value.file == str(bad) and e.value.path is None
    assert str(e.value) == str(bad) + ": nodes[0].mesh: refers to meshes[5], which does not exist"


def test_a_scene_made_by_new_alone_is_refused():
    # Scene.__new__ without __init__ holds no scene: a TypeError, not a
    # crash, however many are made (their storage is reused).
    for _ in range(64):
        s = glanz.Scene.__new__(glanz.Scene)
        assert s.json is None and s.file == ""
        for call in (lambda: glanz.render(s), lambda: glanz.info(s), lambda: glanz.render(s, spp=4)):
            with pytest.raises(TypeError, match="Scene.__new__ without __init__"):
                call()
        with pytest.raises(glanz.InputError):
            s.set("image.width", 8)
    glanz.render(small(glanz.Scene.load(OCCLUDER)))


def test_info_is_the_plan_glanz_info_prints():
    import subprocess
    from conftest import GLANZ_EXE
    for path in ("scenes/cornell_point.json", "scenes/shading/tessellation.json", OCCLUDER):
        text = subprocess.run([GLANZ_EXE, "info", path], check=True, capture_output=True, text=True).stdout
        i = glanz.info(glanz.Scene.load(path))
        lines = dict(l.split(":", 1) for l in text.splitlines() if ":" in l)
        g = i["geometry"]
        assert lines["geometry"].strip().startswith(f"{g['triangles']} triangles, {g['vertices']} vertices")
        assert lines["image"].strip().startswith(f"{i['image']['width']}x{i['image']['height']}, {i['image']['spp']} spp")
        assert lines["shadows"].strip() == ("yes" if i["shadows"] else "no")
        assert lines["AOVs"].strip() == (", ".join(i["aovs"]) or "none")
        assert f"about {(i['memory_bytes'] + (1 << 20) - 1) >> 20} MiB" in lines["memory"]
        assert lines["tonemap"].strip().startswith(i["tonemap"] + " ")
        assert lines["camera"].strip().startswith(i["camera"]["type"] + ", eye ")
        assert lines["conventions"].strip() == i["conventions"]
        # The CLI's JSON is the module's dict, value for value.
        cli = json.loads(subprocess.run([GLANZ_EXE, "info", path, "--json"], check=True, capture_output=True,
                                        text=True).stdout)
        assert cli == i
