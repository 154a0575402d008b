#!/usr/bin/env python3
"""Two lcrender builds side by side: lightcuts' time per shading point, as the ratio of build A to build B.

    python3 bench/compare_builds.py A_LCRENDER B_LCRENDER [--res 512] [--vpls 100000] [--repeats 3] [--quick]

For a refactoring that must not cost speed (issue 19: "the whole-image bench's time per point is unchanged"): both
builds render the whole-image bench's two scenes (the Cornell box and killeroo-simple) at its settings - the
defaults and its best (estimatelevels 2 at maxerror 0.05 and 0.07) - in turns A B A B ..., so that the machine's
drift falls on both alike. Time per point = render_seconds / shading_points from each run's --stats JSON (VPL
generation, the tree build and the pre-pass included, as in the whole-image bench); the ratio of each A/B pair is
reported with the median over the pairs, and the images' agreement (every pixel equal, or the largest relative
difference) so that a ratio is never read for two builds that render differently. Standard library only; writes
its JSON and Markdown to bench/out/compare_builds/. --quick: 64x64, 2000 VPLs, 1 repeat (checks the script).
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
SCENES = {"cornell": "scenes/cornell-box/scene-v4.pbrt", "killeroo": "scenes/killeroos/killeroo-simple.pbrt"}
# (scene, extra lightcuts parameters): the defaults, and the whole-image bench's best settings per scene.
RUNS = [("cornell", ""), ("cornell", '"integer estimatelevels" [2] "float maxerror" [0.05]'),
        ("killeroo", ""), ("killeroo", '"integer estimatelevels" [2] "float maxerror" [0.07]')]


def render(lcrender, scene, extra, res, vpls, out_dir, tag):
    stats = out_dir / f"{tag}.json"
    exr = out_dir / f"{tag}.exr"
    spec = f'lightcuts "integer vpls" [{vpls}] {extra}'.strip()
    cmd = [str(lcrender), "--quiet", "--spp", "1", "--resolution", f"{res}x{res}", "--integrator", spec,
           "--stats", str(stats), "--outfile", str(exr), str(REPO / scene)]
    subprocess.run(cmd, check=True)
    st = json.loads(stats.read_text())
    return st["render_seconds"] / max(1, st["shading_points"]), exr


def images_equal(a, b):
    """Whether two EXRs hold the same pixels (idiff from openimageio-tools when present, else the bytes)."""
    try:
        r = subprocess.run(["idiff", "-a", "-fail", "0", "-warn", "0", str(a), str(b)], capture_output=True,
                           text=True)
        return r.returncode == 0, (r.stdout.strip().splitlines() or ["?"])[-1]
    except FileNotFoundError:
        return a.read_bytes() == b.read_bytes(), "bytes compared (idiff not installed)"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--res", type=int, default=512)
    ap.add_argument("--vpls", type=int, default=100000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    if args.quick:
        args.res, args.vpls, args.repeats = 64, 2000, 1
    out = REPO / "bench" / "out" / "compare_builds"
    out.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix="compare_builds_"))
    rows = []
    for scene, extra in RUNS:
        ratios, ta, tb = [], [], []
        same = None
        for k in range(args.repeats):
            a, ea = render(args.a, SCENES[scene], extra, args.res, args.vpls, work, f"a{k}")
            b, eb = render(args.b, SCENES[scene], extra, args.res, args.vpls, work, f"b{k}")
            ta.append(a), tb.append(b), ratios.append(a / b)
            if same is None:
                same = images_equal(ea, eb)
        row = {"scene": scene, "settings": extra or "defaults", "ratio_median": statistics.median(ratios),
               "ratios": ratios, "a_us_per_point": [1e6 * t for t in ta], "b_us_per_point": [1e6 * t for t in tb],
               "images_equal": same[0], "idiff": same[1]}
        rows.append(row)
        print(f"{scene:9s} {row['settings']:48s} A/B {row['ratio_median']:.4f} "
              f"(pairs {', '.join(f'{r:.3f}' for r in ratios)}), images equal: {same[0]}", flush=True)
    report = {"a": str(args.a), "b": str(args.b), "resolution": args.res, "vpls": args.vpls,
              "repeats": args.repeats, "cpus": os.cpu_count(), "rows": rows}
    (out / "compare_builds.json").write_text(json.dumps(report, indent=2))
    lines = ["| scene | settings | A/B time per point (median) | pairs | A us/point | B us/point | same image |",
             "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['scene']} | {r['settings']} | {r['ratio_median']:.4f} | "
                     f"{', '.join(f'{x:.3f}' for x in r['ratios'])} | {statistics.median(r['a_us_per_point']):.1f} | "
                     f"{statistics.median(r['b_us_per_point']):.1f} | {r['images_equal']} |")
    (out / "compare_builds.md").write_text("\n".join(lines) + "\n")
    return 0 if all(r["images_equal"] for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
