#!/usr/bin/env python3
"""Load, BVH and memory of a million-triangle mesh, for docs/performance.md
("Large meshes"), run on demand:

    tools/big_mesh.py [--glanz build/glanz] [--triangles 1000000] [--runs 3] [--keep DIR]

Writes a UV sphere of about --triangles triangles with vertex normals as
binary PLY and as OBJ (`f v//vn`), and a 64x64 scene for each, then renders
each with `glanz render --stats` --runs times, alternating. Per format it
prints the medians of time.load (the import, normals and checks), time.bvh
(the Embree build) and their sum, the peak resident set of the glanz
process (/usr/bin/time's maximum resident set size), and the
bytes a triangle above a scene with one box (what the libraries take), with
the targets beside them. Exit status 1 when a target is missed.
"""
import argparse
import json
import math
import os
import statistics
import struct
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET_S = {"ply": 0.6, "obj": 1.0}  # load + BVH
TARGET_B_PER_TRIANGLE = 100


def sphere(triangles):
    """Positions, normals and triangles of a UV sphere of radius 1 with
    `segments` around and `rings` from pole to pole: 2 * segments * (rings - 1)
    triangles, the poles as single vertices."""
    segments = max(3, round(math.sqrt(triangles)))
    rings = max(2, round(triangles / (2 * segments)) + 1)
    verts = [(0.0, 1.0, 0.0)]
    for r in range(1, rings):
        theta = math.pi * r / rings
        y, s = math.cos(theta), math.sin(theta)
        for k in range(segments):
            phi = 2 * math.pi * k / segments
            verts.append((s * math.cos(phi), y, s * math.sin(phi)))
    verts.append((0.0, -1.0, 0.0))
    south = len(verts) - 1
    ring = lambda r, k: 1 + (r - 1) * segments + k % segments
    tris = [(0, ring(1, k + 1), ring(1, k)) for k in range(segments)]
    for r in range(1, rings - 1):
        for k in range(segments):
            a, b, c, d = ring(r, k), ring(r, k + 1), ring(r + 1, k), ring(r + 1, k + 1)
            tris += [(a, b, d), (a, d, c)]
    tris += [(south, ring(rings - 1, k), ring(rings - 1, k + 1)) for k in range(segments)]
    return verts, tris


def write_ply(path, verts, tris):
    with open(path, "wb") as f:
        f.write((f"ply\nformat binary_little_endian 1.0\nelement vertex {len(verts)}\n"
                 "property float x\nproperty float y\nproperty float z\n"
                 "property float nx\nproperty float ny\nproperty float nz\n"
                 f"element face {len(tris)}\nproperty list uchar int vertex_indices\n"
                 "end_header\n").encode())
        f.write(b"".join(struct.pack("<6f", *v, *v) for v in verts))
        f.write(b"".join(struct.pack("<B3i", 3, *t) for t in tris))


def write_obj(path, verts, tris):
    with open(path, "w") as f:
        f.write("".join(f"v {x:.7g} {y:.7g} {z:.7g}\n" for x, y, z in verts))
        f.write("".join(f"vn {x:.7g} {y:.7g} {z:.7g}\n" for x, y, z in verts))
        f.write("".join(f"f {a + 1}//{a + 1} {b + 1}//{b + 1} {c + 1}//{c + 1}\n" for a, b, c in tris))


def scene(path, obj):
    path.write_text(json.dumps({
        "camera": {"eye": [0, 0.5, 3.5], "target": [0, 0, 0], "up": [0, 1, 0], "fovy": 45},
        "image": {"width": 64, "height": 64, "spp": 1},
        "materials": {"m": {"diffuse": 0.7}},
        "objects": [obj],
        "lights": [{"type": "point", "position": [3, 4, 5], "intensity": 40}],
    }))


def run(glanz, scene_path, out_dir):
    """time.load, time.bvh and the peak RSS in bytes of one render. The
    peak is /usr/bin/time's: a child's peak counts the memory of the process
    it was forked from, which for time(1) is small, for Python not."""
    stats = out_dir / "stats.json"
    out = subprocess.run(["/usr/bin/time", "-f", "%M", str(glanz), "render", str(scene_path),
                          "-o", str(out_dir / "out.png"), "--quiet", "--stats", str(stats)],
                         capture_output=True, text=True)
    if out.returncode != 0:
        raise SystemExit(f"big_mesh.py: rendering {scene_path} failed:\n{out.stderr.strip()}")
    t = json.loads(stats.read_text())["time"]
    return t["load"], t["bvh"], int(out.stderr.split()[-1]) * 1024


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--glanz", type=Path, default=ROOT / "build" / "glanz")
    ap.add_argument("--triangles", type=int, default=1_000_000)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--keep", type=Path, help="write the meshes and scenes here and keep them")
    a = ap.parse_args()
    work = a.keep or Path(tempfile.mkdtemp(prefix="glanz_big_mesh_"))
    work.mkdir(parents=True, exist_ok=True)
    verts, tris = sphere(a.triangles)
    n = len(tris)
    write_ply(work / "sphere.ply", verts, tris)
    write_obj(work / "sphere.obj", verts, tris)
    scene(work / "box.json", {"shape": "box", "min": [-0.5, -0.5, -0.5], "max": [0.5, 0.5, 0.5], "material": "m"})
    for fmt in ("ply", "obj"):
        scene(work / f"{fmt}.json", {"shape": "mesh", "file": f"sphere.{fmt}", "material": "m"})
    print(f"sphere: {n} triangles, {len(verts)} vertices; PLY {os.path.getsize(work / 'sphere.ply') / 1e6:.1f} MB, "
          f"OBJ {os.path.getsize(work / 'sphere.obj') / 1e6:.1f} MB; {a.runs} runs each, alternating", flush=True)
    runs = {k: [] for k in ("box", "ply", "obj")}
    for _ in range(a.runs):
        for k in runs:
            runs[k].append(run(a.glanz, work / f"{k}.json", work))
    med = lambda k, i: statistics.median(r[i] for r in runs[k])
    base = med("box", 2)
    print(f"one box: peak RSS {base / 2**20:.1f} MiB")
    print(f"{'format':6s} {'load s':>7s} {'bvh s':>7s} {'total s':>8s} {'target':>7s} {'peak MiB':>9s} {'B/tri':>6s} {'target':>7s}")
    ok = True
    for fmt in ("ply", "obj"):
        total = statistics.median(r[0] + r[1] for r in runs[fmt])
        per = (med(fmt, 2) - base) / n
        ok &= total <= TARGET_S[fmt] and per <= TARGET_B_PER_TRIANGLE
        print(f"{fmt:6s} {med(fmt, 0):7.3f} {med(fmt, 1):7.3f} {total:8.3f} {TARGET_S[fmt]:7.2f} "
              f"{med(fmt, 2) / 2**20:9.1f} {per:6.1f} {TARGET_B_PER_TRIANGLE:7d}  "
              f"total/target {total / TARGET_S[fmt]:.2f}")
    if not a.keep:
        for f in work.iterdir():
            f.unlink()
        work.rmdir()
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
