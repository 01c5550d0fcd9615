#!/usr/bin/env python3
"""The farm on the local Slurm cluster (tests/slurm/cluster_fixture.sh):

    farm_test.py tiles|sweep|kill --glanz GLANZ --work DIR --marker FILE

tiles: a shipped scene as 4 tiles through glanz-farm render, the merge equal
       to one glanz render in every pixel of every channel;
sweep: a 3-line sweep, sweep.csv checked against each task's own stats and
       against what the lines ask for;
kill:  one tile cancelled while it runs is submitted again, and the merge is
       still equal to one glanz render.
usage: bad input (arguments, glanz options, sets files, folders, a missing
       or failing sbatch) ends with a one-line message and exit status 2,
       before anything is submitted, and an earlier output stays;
incomplete: the final job refuses to merge when a part is missing.
The last two need no cluster. Exits 77 (skip) only when the fixture found
that Slurm cannot start here.
"""
import argparse
import csv
import json
import os
import runpy
import shlex
import subprocess
import sys
import time
from math import log
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
FARM = ROOT / "tools" / "slurm" / "glanz-farm"
SCENE = ROOT / "scenes" / "area" / "cornell_area.json"
SKIP = 77
# A hang guard for the waiting glanz-farm, far above the seconds these take.
TIMEOUT_S = 240
# The same for a glanz-farm that must refuse at once.
REFUSE_TIMEOUT_S = 60


def check(cond, msg):
    if not cond:
        raise SystemExit(f"FAIL: {msg}")


def cluster_or_skip(marker):
    cluster_dir = os.environ.get("GLANZ_CLUSTER_DIR", "/tmp/glanz-cluster")
    os.environ["SLURM_CONF"] = f"{cluster_dir}/slurm.conf"
    text = Path(marker).read_text() if marker and Path(marker).exists() else ""
    if not text.startswith("unavailable") and \
            subprocess.run(["sinfo", "-h"], capture_output=True).returncode == 0:
        return
    if text.startswith("unavailable") and os.environ.get("CI") != "true":
        print("SKIP: Slurm cannot start on this machine:\n" + text.split("\n", 1)[1])
        sys.exit(SKIP)
    raise SystemExit(f"FAIL: no Slurm cluster at {os.environ['SLURM_CONF']} "
                     f"(fixture: {text.strip() or 'did not run'})")


def farm(*args, cwd):
    cmd = [sys.executable, str(FARM), *map(str, args)]
    print("$ " + shlex.join(cmd), flush=True)
    return subprocess.Popen(cmd, cwd=cwd, stderr=subprocess.PIPE, text=True)


def finish(proc):
    _, err = proc.communicate(timeout=TIMEOUT_S)
    sys.stdout.write(err)
    return proc.returncode, err


def same_pixels(a, b):
    """Every channel of every pixel equal: idiff with a threshold of 0
    fails on any difference, and on differing channel lists or sizes."""
    out = subprocess.run(["idiff", "-a", "-fail", "0", "-warn", "0", str(a), str(b)],
                         capture_output=True, text=True)
    print(out.stdout.strip())
    return out.returncode == 0


def reference(glanz, sets, out):
    subprocess.run([str(glanz), "render", str(SCENE), "-o", str(out), "--quiet", *sets],
                   check=True)


def test_tiles(glanz, work):
    # A seed other than 0 (the scene's): every tile must use it.
    sets = ["--set", "image.width=40", "--set", "image.height=30", "--spp", "9", "--seed", "5"]
    out = work / "tiles.exr"
    proc = farm("render", SCENE, "-o", out, "--tiles", 4, "--glanz", glanz, "--", *sets,
                cwd=work)
    rc, _ = finish(proc)
    check(rc == 0, f"glanz-farm render exited {rc}")
    parts = sorted((work / "tiles.exr.parts").glob("part_*.exr"))
    check(len(parts) == 4, f"4 parts expected, found {len(parts)}")
    # The merge sums the parts' stats: one primary ray per pixel sample means
    # the tiles cover each pixel exactly once (overlaps that agree would
    # merge to the same image).
    stats = json.loads((work / "tiles.exr.parts" / "merge.stats.json").read_text())
    check(stats["rays"]["primary"] == 40 * 30 * 9, f"{stats['rays']['primary']} primary rays")
    reference(glanz, sets, work / "single.exr")
    check(same_pixels(out, work / "single.exr"), "the merged tiles differ from one render")


def flat(value, prefix=""):
    if isinstance(value, dict):
        out = {}
        for k, v in value.items():
            out.update(flat(v, f"{prefix}.{k}" if prefix else k))
        return out
    return {prefix: value}


def test_sweep(glanz, work):
    lines = ["--set image.width=12 --set image.height=8 --seed 1",
             "--set image.width=16 --set image.height=10 --spp 9 --seed 2",
             "--set image.width=8 --set image.height=8 --spp 4 --set 'materials.red.diffuse=[1, 0, 0]'"]
    # What each line asks for: width, height, spp (the scene's own is 4).
    asked = [(12, 8, 4), (16, 10, 9), (8, 8, 4)]
    sets = work / "sets.txt"
    sets.write_text("# width, height, samples\n" + "\n".join(lines) + "\n\n")
    out = work / "sweep"
    rc, _ = finish(farm("sweep", SCENE, "--sets", sets, "--out", out, "--glanz", glanz, cwd=work))
    check(rc == 0, f"glanz-farm sweep exited {rc}")
    with open(out / "sweep.csv", newline="") as f:
        reader = csv.DictReader(f)
        columns, rows = reader.fieldnames, list(reader)
    check(len(rows) == 3, f"3 rows expected, got {len(rows)}")
    for col in ("task", "line", "set:image.width", "set:image.height", "--spp", "--seed",
                "set:materials.red.diffuse", "width", "height", "spp", "rays.primary",
                "time.total", "triangles"):
        check(col in columns, f"column {col} missing from {columns}")
    for k, (row, line, (w, h, spp)) in enumerate(zip(rows, lines, asked)):
        check(row["task"] == str(k) and row["line"] == line, f"row {k}: task/line {row}")
        stats = flat(json.loads((out / f"task_{k}.stats.json").read_text()))
        check((out / f"task_{k}.exr").exists(), f"task_{k}.exr missing")
        for key, value in stats.items():
            cell = row[key]
            if isinstance(value, (int, float)) and not isinstance(value, bool):
                same = cell != "" and float(cell) == value
            else:
                same = (cell if isinstance(value, str) else json.loads(cell or "null")) == value
            check(same, f"row {k}: {key} is {cell!r}, the stats say {value!r}")
        check(row["set:image.width"] == str(w) and row["set:image.height"] == str(h),
              f"row {k}: overrides {row['set:image.width']}x{row['set:image.height']}")
        check(row["--spp"] == ("" if k == 0 else str(spp)), f"row {k}: --spp {row['--spp']!r}")
        check(row["--seed"] == ("" if k == 2 else str(k + 1)), f"row {k}: --seed {row['--seed']!r}")
        check(row["set:materials.red.diffuse"] == ("[1, 0, 0]" if k == 2 else ""),
              f"row {k}: red {row['set:materials.red.diffuse']!r}")
        # One primary ray per pixel sample: the stats belong to this line.
        check((int(row["width"]), int(row["height"]), int(row["spp"])) == (w, h, spp),
              f"row {k}: rendered {row['width']}x{row['height']} at {row['spp']} spp")
        check(int(row["rays.primary"]) == w * h * spp, f"row {k}: {row['rays.primary']} primary rays")


def test_kill(glanz, work):
    # spp 4096 makes each 12x12 tile take seconds on one thread, so that
    # one is still running when it is cancelled.
    sets = ["--set", "image.width=24", "--set", "image.height=24", "--spp", "4096"]
    out = work / "killed.exr"
    proc = farm("render", SCENE, "-o", out, "--tiles", 4, "--glanz", glanz, "--", *sets,
                cwd=work)
    victim = None
    deadline = time.time() + TIMEOUT_S
    while victim is None and time.time() < deadline and proc.poll() is None:
        q = subprocess.run(["squeue", "-h", "-r", "--me", "-o", "%F|%K|%T|%Z|%j"],
                           capture_output=True, text=True).stdout.split()
        for line in q:
            job, index, state, cwd, name = line.split("|")
            if cwd == str(work) and name == "glanz-render" and state == "RUNNING":
                victim = (job, index)
                break
        time.sleep(0.1)
    check(victim is not None, "no tile was seen running")
    # Cancelled while running: the tile's first log has glanz's command
    # line but no part was written.
    subprocess.run(["scancel", f"{victim[0]}_{victim[1]}"], check=True)
    rc, err = finish(proc)
    check(rc == 0, f"glanz-farm render exited {rc}")
    check(f"task {victim[1]} failed (CANCELLED" in err, "the cancelled tile was not reported")
    logs = sorted((work / "killed.exr.parts" / "logs").glob(f"task_{victim[1]}.*.log"))
    check(len(logs) == 2, f"task {victim[1]}: 2 attempts expected, logs {logs}")
    reference(glanz, sets, work / "single_killed.exr")
    check(same_pixels(out, work / "single_killed.exr"),
          "the merge after a retried tile differs from one render")


def stub(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    path.chmod(0o755)
    return path


def run_farm(args, work, path):
    """glanz-farm with only `path` on PATH: the stub Slurm commands there, so
    that nothing reaches a real cluster."""
    try:
        return subprocess.run([sys.executable, str(FARM), *map(str, args)], capture_output=True,
                              text=True, cwd=work, env=dict(os.environ, PATH=str(path)),
                              timeout=REFUSE_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        raise SystemExit(f"FAIL: {args}: no answer in {REFUSE_TIMEOUT_S} s")


def every_column_grid(width, height, n):
    """The grid tile_grid must find, by trying every column count."""
    best = None
    for cols in range(1, n + 1):
        rows = n // cols
        if cols * rows != n or cols > width or rows > height:
            continue
        badness = abs(log((width / cols) / (height / rows)))
        if best is None or badness < best[0]:
            best = (badness, cols, rows)
    return best and best[1:]


def test_usage(glanz, work):
    (work / "bad.txt").write_text("--set image.width=8 -o x.exr\n")
    (work / "attached.txt").write_text("--seed 1\n-o/tmp/x.exr --seed 1\n")
    (work / "quote.txt").write_text("--set 'image.width=8\n")
    (work / "ok.txt").write_text("--seed 1\n--seed 2\n")
    (work / "five.txt").write_text("".join(f"--seed {k}\n" for k in range(5)))
    (work / "badset.txt").write_text("--seed 1\n\n--set image.width=-5\n")
    (work / "badspp.txt").write_text("# spp\n--spp 3\n")
    (work / "latin1.txt").write_bytes(b"--seed 1\n\xff--seed 2\n")
    (work / "afile").write_text("a file, not a folder")
    # Slurm stand-ins: sbatch that accepts (and logs), one that refuses, a
    # cluster whose arrays hold 4 tasks, and no Slurm at all.
    log_file = work / "sbatch.log"
    accepts = '#!/bin/sh\necho "$*" >> ' + shlex.quote(str(log_file)) + '\necho 4242\n'
    slurm = work / "slurm-ok"
    stub(slurm / "sbatch", accepts)
    refusing = work / "slurm-refuses"
    stub(refusing / "sbatch", '#!/bin/sh\necho "sbatch: error: Invalid partition name specified" >&2\n'
                              'exit 1\n')
    small = work / "slurm-small"
    stub(small / "sbatch", accepts)
    stub(small / "scontrol", '#!/bin/sh\necho "MaxArraySize            = 4"\n')
    no_slurm = work / "no-slurm"
    no_slurm.mkdir(exist_ok=True)
    # Earlier results, which no refused run may remove or replace.
    keep = [work / "keep.png", work / "keep" / "sweep.csv", work / "keep" / "task_0.exr",
            work / "keep" / "task_0.stats.json"]
    (work / "keep").mkdir(exist_ok=True)
    for f in keep:
        f.write_text("earlier")
    render = ["render", SCENE, "-o", work / "u.exr", "--glanz", glanz]
    kept = ["render", SCENE, "-o", work / "keep.png", "--no-wait", "--glanz", glanz]
    sweep = ["sweep", SCENE, "--out", work / "keep", "--no-wait", "--glanz", glanz, "--sets"]
    cases = [
        (["render", SCENE, "-o", work / "u.exr", "--glanz", glanz], "required: --tiles"),
        (render + ["--tiles", "0"], "--tiles must be at least 1"),
        (render + ["--tiles", "x"], "invalid int value"),
        (render + ["--tiles", "2", "--retries", "-1"], "--retries must be 0 or more"),
        (["render", SCENE, "-o", work / "u.bmp", "--tiles", 2, "--glanz", glanz],
         "u.bmp: the output must be .exr, .png, .jpg or .tif"),
        (render + ["--tiles", "2", "--", "--region", "0,0,1,1"], "sets --region itself"),
        (render + ["--tiles", "2", "--", "-ox.exr"], "sets -o itself"),
        (render + ["--tiles", "2", "--glanz", work / "none"], "glanz executable not found"),
        (["render", work / "none.json", "-o", work / "u.exr", "--tiles", 2, "--glanz", glanz],
         "scene not found"),
        # 8 x 8 pixels cannot be 65 tiles (65 = 5 x 13 needs 13 rows or columns).
        (render + ["--tiles", "65", "--", "--set", "image.width=8", "--set", "image.height=8"],
         "does not fit a 8x8 image"),
        (["sweep", SCENE, "--sets", work / "bad.txt", "--out", work, "--glanz", glanz],
         "sets -o itself"),
        (sweep + [work / "attached.txt"], "attached.txt:2: the farm sets -o itself"),
        (["sweep", SCENE, "--sets", work / "quote.txt", "--out", work, "--glanz", glanz],
         "quote.txt:1: No closing quotation"),
        (["sweep", SCENE, "--sets", work / "none.txt", "--out", work, "--glanz", glanz],
         "--sets file not found"),
        (sweep + [work / "latin1.txt"], "latin1.txt:2: not UTF-8 (byte 0xff at column 1)"),
        (["frobnicate"], "invalid choice"),
        # What the merge could not write is refused before anything is submitted.
        (["render", SCENE, "-o", work / "u.png", "--tiles", 2, "--glanz", glanz, "--",
          "--set", 'output.aovs=["depth"]'],
         'u.png: the "depth" AOV (output.aovs) has no form in an 8- or 16-bit image'),
        # Every glanz option of every task is checked, those glanz info does
        # not take by the farm itself.
        (kept + ["--tiles", 2, "--", "--bogus"], 'glanz info: unknown option "--bogus"'),
        (kept + ["--tiles", 2, "--", "--spp", "3"], "--spp: expected a square number"),
        (kept + ["--tiles", 2, "--", "--spp", "4", "--stats"], "--stats needs a value"),
        (kept + ["--tiles", 2, "--", "--threads", "0"],
         '--threads: expected an integer in [1, 4096], got "0"'),
        (kept + ["--tiles", 2, "--", "--quiet=yes"], "--quiet takes no value"),
        (kept + ["--tiles", 2, "--", "--help"], "--help: the task would print glanz's help"),
        (kept + ["--tiles", 2, "--", "--target-error", "0.1"], "the image has a target error (0.1)"),
        (kept + ["--tiles", 2, "--", "extra.json"], 'unexpected argument "extra.json"'),
        (sweep + [work / "badset.txt"],
         "badset.txt:3: glanz info: --set image.width=-5 on " + str(SCENE)),
        (sweep + [work / "badspp.txt"], "badspp.txt:2: glanz info: --spp: expected a square number"),
        (sweep + [work / "ok.txt", "--", "--seed"], "glanz info: --seed needs a value"),
        # No array larger than Slurm's MaxArraySize: its default where
        # scontrol does not answer, else the cluster's own.
        (kept + ["--tiles", 1000000000], "--tiles 1000000000: more than the 1001 tasks"),
        (kept + ["--tiles", 1002], "--tiles 1002: more than the 1001 tasks"),
        (kept + ["--tiles", 5], "--tiles 5: more than the 4 tasks", small),
        (sweep + [work / "five.txt"], "five.txt: 5 task lines: more than the 4 tasks", small),
        # No sbatch, or one that refuses: nothing submitted, nothing lost.
        (kept + ["--tiles", 2], "sbatch not found on PATH", no_slurm),
        (sweep + [work / "ok.txt"], "sbatch not found on PATH", no_slurm),
        (kept + ["--tiles", 2],
         "sbatch failed (exit status 1): sbatch: error: Invalid partition name specified", refusing),
        (sweep + [work / "ok.txt"], "sbatch failed (exit status 1)", refusing),
        # Folders that cannot be made.
        (["sweep", SCENE, "--sets", work / "ok.txt", "--out", work / "afile", "--no-wait",
          "--glanz", glanz], "afile: cannot make the folder: Not a directory"),
        (kept + ["--tiles", 2, "--work", "/proc/nope"], "/proc/nope: cannot make the folder"),
    ]
    # A glanz that starts but fails or crashes is an error, not a reason to
    # skip the checks.
    crashing = stub(work / "crashing-glanz", '#!/bin/sh\necho "glanz: internal error: std::bad_alloc" >&2\n'
                                             'kill -ABRT $$\n')
    failing = stub(work / "failing-glanz", "#!/bin/sh\nexit 1\n")
    cases += [
        (kept[:-1] + [crashing, "--tiles", 2],
         "glanz info failed (killed by SIGABRT), so the tasks cannot be checked: internal error"),
        (kept[:-1] + [failing, "--tiles", 2], "glanz info failed (exit status 1)"),
        (sweep[:-2] + [failing, "--sets", work / "ok.txt"], "glanz info failed (exit status 1)"),
    ]
    # Where glanz cannot run (not a program of this machine, or built for
    # another CPU), the farm reads the size from the scene itself, and says
    # so when it cannot.
    foreign = stub(work / "foreign-glanz", "not a program of this machine\n")
    other_cpu = stub(work / "other-cpu-glanz", "#!/bin/sh\nkill -ILL $$\n")
    (work / "scene.glb").write_bytes(b"glTF\x02\x00\x00\x00\xff\xfe")
    (work / "scene.json").write_text('{"image": {"width": 16, "height": 8}}')
    cases += [
        (["render", work / "scene.glb", "-o", work / "u.exr", "--tiles", 2, "--glanz", foreign],
         "scene.glb: cannot find the image size: glanz info did not run here (Exec format error)"),
        (["render", work / "scene.json", "-o", work / "u.exr", "--tiles", 2, "--glanz", foreign,
          "--", "--set", "image.width=wide"],
         "cannot read the scene and its --set values itself (invalid literal for int()"),
        # The size it read: 16 x 8 has no 17 tiles.
        (["render", work / "scene.json", "-o", work / "u.exr", "--tiles", 17, "--glanz", other_cpu],
         "does not fit a 16x8 image"),
    ]
    for args, message, *path in cases:
        out = run_farm(args, work, path[0] if path else slurm)
        check(out.returncode == 2 and message in out.stderr and "Traceback" not in out.stderr,
              f"{args}: exit {out.returncode}, {out.stderr!r}; expected 2 and {message!r}")
        for f in keep:
            check(f.exists() and f.read_text() == "earlier", f"{args}: {f} was removed or replaced")
    check(not (work / "u.exr.parts").exists() and not (work / "u.png.parts").exists(),
          "a refused render left a folder")

    # What is accepted is submitted, and the earlier OUT stays until the merge
    # replaces it. The array is given as a range, whatever its size.
    log_file.unlink(missing_ok=True)
    out = run_farm(kept + ["--tiles", 4], work, small)
    check(out.returncode == 0 and "--array=0-3 " in log_file.read_text(),
          f"4 tiles: exit {out.returncode}, {out.stderr!r}, sbatch got {log_file.read_text()!r}")
    check((work / "keep.png").read_text() == "earlier", "a submitted render removed the earlier OUT")
    out = run_farm(["render", work / "scene.json", "-o", work / "read.exr", "--tiles", 2, "--no-wait",
                    "--glanz", foreign], work, slurm)
    check(out.returncode == 0 and "glanz info did not run here (Exec format error)" in out.stderr,
          f"render where glanz cannot run: exit {out.returncode}, {out.stderr!r}")

    farm_code = runpy.run_path(str(FARM))
    check(farm_code["array_spec"]([0, 1, 2, 5, 7, 8]) == "0-2,5,7-8", "--array of 0,1,2,5,7,8")
    # The grid is the one of trying every column count, found from the divisors.
    for width, height in ((1920, 1080), (40, 30), (8, 8), (1, 500), (333, 7)):
        for n in range(1, 130):
            got, want = farm_code["tile_grid"](width, height, n), every_column_grid(width, height, n)
            check(got == want, f"tile_grid({width}, {height}, {n}) is {got}, expected {want}")
    # A prime near 10^9 on a huge image: only sqrt(n) divisors to try (every
    # column count would take minutes).
    check(farm_code["tile_grid"](10**5, 10**5, 999999937) is None, "a prime tile count fits")


def test_incomplete(glanz, work):
    # Two tasks, the second without its status (killed): no merge runs.
    folder, out = work / "parts", work / "merged.exr"
    (folder / "status").mkdir(parents=True, exist_ok=True)
    out.unlink(missing_ok=True)
    parts = [folder / "part_0.exr", folder / "part_1.exr"]
    parts[0].write_text("a part")
    (folder / "status" / "task_0.rc").write_text("0\n")
    (folder / "status" / "task_1.rc").unlink(missing_ok=True)
    spec = {"kind": "render", "tasks": [["true"], ["true"]], "products": [[str(p)] for p in parts],
            "merge": ["touch", str(out)], "result": str(out)}
    (folder / "farm.json").write_text(json.dumps(spec))
    final = subprocess.run([sys.executable, str(FARM), "_final", str(folder)],
                           capture_output=True, text=True)
    check(final.returncode == 2 and "refusing to merge: missing task 1" in final.stderr,
          f"final job on an incomplete set: exit {final.returncode}, {final.stderr!r}")
    check(not out.exists(), "the merge ran on an incomplete set")
    check((folder / "status" / "final.rc").read_text().strip() == "2", "final status not recorded")
    # With both parts there, it does run.
    parts[1].write_text("a part")
    (folder / "status" / "task_1.rc").write_text("0\n")
    final = subprocess.run([sys.executable, str(FARM), "_final", str(folder)])
    check(final.returncode == 0 and out.exists(), "the merge did not run on a complete set")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("test", choices=["tiles", "sweep", "kill", "usage", "incomplete"])
    ap.add_argument("--glanz", type=Path, required=True)
    ap.add_argument("--work", type=Path, required=True)
    ap.add_argument("--marker")
    args = ap.parse_args()
    if args.test in ("tiles", "sweep", "kill"):
        cluster_or_skip(args.marker)
    work = args.work.resolve() / args.test
    work.mkdir(parents=True, exist_ok=True)
    tests = {"tiles": test_tiles, "sweep": test_sweep, "kill": test_kill, "usage": test_usage,
             "incomplete": test_incomplete}
    tests[args.test](args.glanz, work)
    print(f"PASS: {args.test}")


if __name__ == "__main__":
    main()
