#!/usr/bin/env python3
"""Lightcuts against vpl on the whole 512x512 image of the issue's two target scenes (about 55 minutes).

    python3 bench/lightcuts_whole_image.py [--quick] [--lcrender PATH] [--reuse] [--no-venv]

bench/lightcuts_bench.py compares lightcuts with vpl on 96x96 crops, since vpl over the whole image costs 15-20
minutes per scene. This script pays that once: vpl and lightcuts on every pixel of the Cornell box and
killeroo-simple at 512x512 with 100k VPLs (maxerror 0.04 to 0.01, 0.02 without penumbra refinement, and 0.07 to
0.04 with four representatives per estimate), so the speed-up includes what a real render amortizes (VPL
generation, tree build, pre-pass) and the accuracy covers every pixel. A direct-light-only path render (maxdepth 1) splits the pixels into those that receive no direct light
(umbra: lit by VPLs of indirect light alone) and the rest. Writes docs/bench/lightcuts_whole_image.md and .json;
images go to bench/out/lightcuts-whole/.

Uses bench/.venv made by bench/lightcuts_bench.py (run that once first, or pass --no-venv inside an environment
with its requirements). --quick (64x64, 2000 VPLs, report in bench/out/lightcuts-whole-quick/) only checks that
the script runs. Exit status 0 when everything ran, 2 when something could not run.
"""

import argparse
import datetime
import json
import os
import sys
from pathlib import Path

BENCH_DIR = Path(__file__).resolve().parent
REPO_ROOT = BENCH_DIR.parent
sys.path.insert(0, str(BENCH_DIR))
import lightcuts_bench as lb  # noqa: E402  (specs, git and machine info shared with the crop bench)

SCENE_KEYS = ("cornell", "killeroo")  # the issue's target scenes
FULL_SIZE = {"res": 512, "vpls": 100000}  # the issue's targets
QUICK_SIZE = {"res": 64, "vpls": 2000}  # --quick
# (maxerror, penumbrascale, estimatelevels): the defaults (None) at five maxerrors, without penumbra refinement (1)
# at 0.02, and estimates from four representatives (estimatelevels 2) at four larger maxerrors.
RUNS = ((0.04, None, None), (0.03, None, None), (0.02, None, None), (0.015, None, None), (0.01, None, None),
        (0.02, 1, None), (0.07, None, 2), (0.06, None, 2), (0.05, None, 2), (0.04, None, 2))
DIRECT_SPP = 16  # of the maxdepth-1 path render that finds the pixels without direct light
TIMING_REPEATS = 2


def classes(tools, direct_rgb):
    """Pixel masks: 'umbra' receives no direct light at any of the direct render's samples, 'direct' the rest."""
    umbra = tools.luminance(direct_rgb) <= 0.0
    return {"umbra": umbra, "direct": ~umbra}


def by_class(tools, rel, cut, masks):
    out = {}
    for name, m in masks.items():
        n = int(m.sum())
        out[name] = {"share": float(m.mean()), "pixels": n,
                     "within_2pct": float((rel[m] <= tools.PIXEL_TOLERANCE).mean()) if n else None,
                     "rel_error_mean": float(rel[m].mean()) if n else None,
                     "mean_cut": float(cut[m].mean()) if n else None,
                     "share_at_maxcutsize": float((cut[m] >= lb.MAXCUTSIZE - 0.5).mean()) if n else None}
    return out


def run_scene(tools, runner, key, size):
    sc = lb.SCENES[key]
    path = REPO_ROOT / sc["file"]
    resolution, vpls = size["res"], size["vpls"]
    ref = runner.render(f"{key}_whole_vpl", path, lb.vpl_spec(vpls), resolution)
    ref_rgb = tools.read_rgb(ref["exr"])
    direct = runner.render(f"{key}_whole_direct", path, 'path "integer maxdepth" [1]', resolution, spp=DIRECT_SPP)
    masks = classes(tools, tools.read_rgb(direct["exr"]))
    vsum = tools.run_summary(ref)
    out = {"label": sc["label"], "file": sc["file"], "vpl": vsum, "direct_run": tools.run_summary(direct),
           "lightcuts": []}
    for me, ps, levels in RUNS:
        name = (f"{key}_whole_lc_me{me}" + ("" if ps is None else f"_ps{ps}") +
                ("" if levels is None else f"_el{levels}"))
        run = runner.render(name, path, lb.lc_spec(vpls, me, penumbrascale=ps, estimatelevels=levels), resolution,
                            repeat=TIMING_REPEATS)
        st, maps, _ = lb.accuracy_vs_vpl(tools, run, ref_rgb)
        cut = tools.read_channels(run["exr"], ["lightcuts.cutsize"])[..., 0]
        row = {"maxerror": me, "penumbrascale": ps, "estimatelevels": levels, **tools.run_summary(run),
               "accuracy": st,
               "by_class": by_class(tools, maps["rel"], cut, masks)}
        row["speedup_render"] = ref["stats"]["render_seconds"] / run["stats"]["render_seconds"]
        row["speedup_cpu"] = ref["cpu_seconds"] / run["cpu_seconds"]
        row["speedup_shading"] = vsum["shading_seconds"] / row["shading_seconds"]
        out["lightcuts"].append(row)
    return out


def setting(row):
    """The maxerror column: the maxerror, and the penumbrascale and estimatelevels when not the defaults."""
    ps, levels = row.get("penumbrascale"), row.get("estimatelevels")
    return (f"{row['maxerror']}" + ("" if ps is None else f", penumbrascale {ps}") +
            ("" if levels is None else f", estimatelevels {levels}"))


def pct(x):
    return "-" if x is None else f"{100 * x:.1f} %"


def report(res):
    lines = ["# Lightcuts against vpl on the whole image", "",
             f"Written by `bench/lightcuts_whole_image.py` (numbers in `lightcuts_whole_image.json` beside this "
             f"file). Run {res['started']} with `{res['command']}`: {res['bench_seconds'] / 60:.1f} minutes.", "",
             f"- Machine: {res['machine']['cpu']}, {res['machine']['cores']} cores; 1-minute load average "
             f"{res['load_start'][0]:.2f} at the start, {res['load_end'][0]:.2f} at the end.",
             f"- lcrender `{res['lcrender']}`, git {res['git']['commit']} ({res['git']['modified_tracked_files']} "
             f"tracked files modified), `--nthreads {res['nthreads']}`, `--spp 1`.",
             f"- {res['res']}x{res['res']}, {res['vpls']} VPLs (`maxdepth 5`, `mindist 0.01`, `vplseed 0`), "
             f"lightcuts `maxcutsize {lb.MAXCUTSIZE}`, `minerror 1e-4`, default tree builder and representatives; "
             f"lightcuts timings are the fastest of {TIMING_REPEATS} runs, vpl ran once.",
             f"- Speed-up = vpl time / lightcuts time of the same {res['res'] ** 2:,} pixels: `render_seconds` "
             "(with VPL generation, tree build and pre-pass), CPU seconds of the process, and shading only.",
             f"- Error per pixel: |L_lc - L_vpl| / max(L_vpl, eps) of luminance, eps = 1e-3 x the mean (as in "
             f"lightcuts.md). Umbra: pixels whose `path` maxdepth-1 render ({DIRECT_SPP} spp) is black: no "
             "direct light reaches them, only VPLs of indirect light.", "",
             "| scene | maxerror | vpl render / CPU [s] | lightcuts render / CPU [s] | speed-up: render / CPU / "
             "shading | within 2 % | mean / p99 error | mean luminance diff | mean cut | at maxcutsize |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for key, r in res["scenes"].items():
        v = r["vpl"]
        for row in r["lightcuts"]:
            a = row["accuracy"]
            lines.append(
                f"| {key} | {setting(row)} | {v['render_seconds']:.1f} / {v['cpu_seconds']:.1f} | "
                f"{row['render_seconds']:.2f} / {row['cpu_seconds']:.2f} | {row['speedup_render']:.1f}x / "
                f"{row['speedup_cpu']:.1f}x / {row['speedup_shading']:.1f}x | {pct(a['share_within_2pct'])} | "
                f"{pct(a['rel_error_mean'])} / {pct(a['rel_error_p99'])} | "
                f"{100 * a['mean_luminance_rel_diff']:+.2f} % | {row['mean_cut_size']:.0f} | "
                f"{pct(a['share_at_maxcutsize'])} |")
    lines += ["", "## By lighting: pixels without direct light (umbra) and the rest", "",
              "| scene | maxerror | class | share of pixels | within 2 % | mean error | mean cut "
              "| at maxcutsize |",
              "|---|---|---|---|---|---|---|---|"]
    for key, r in res["scenes"].items():
        for row in r["lightcuts"]:
            for name, c in row["by_class"].items():
                cut = "-" if c["mean_cut"] is None else f"{c['mean_cut']:.0f}"
                lines.append(f"| {key} | {setting(row)} | {name} | {pct(c['share'])} | {pct(c['within_2pct'])} "
                             f"| {pct(c['rel_error_mean'])} | {cut} | {pct(c['share_at_maxcutsize'])} |")
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="64x64, 2000 VPLs: a smoke test of the script")
    ap.add_argument("--lcrender", type=Path, default=lb.LCRENDER)
    ap.add_argument("--nthreads", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--reuse", action="store_true", help="reuse renders whose command and binary are unchanged")
    ap.add_argument("--report-only", action="store_true", help="rewrite the report from the saved JSON")
    ap.add_argument("--docs", type=Path, default=None, help="report folder (default docs/bench; --quick: "
                                                           "bench/out/lightcuts-whole-quick)")
    ap.add_argument("--no-venv", action="store_true", help="use the current python as is")
    args = ap.parse_args()
    if not args.no_venv and not lb.in_bench_venv():
        if not lb.venv_python().exists():
            raise SystemExit("[lightcuts_whole_image] bench/.venv is missing: run bench/lightcuts_bench.py once")
        os.execv(str(lb.venv_python()), [str(lb.venv_python()), str(Path(__file__).resolve())] + sys.argv[1:])
    import lightcuts_tools as tools

    out_dir = BENCH_DIR / "out" / ("lightcuts-whole-quick" if args.quick else "lightcuts-whole")
    size = QUICK_SIZE if args.quick else FULL_SIZE
    args.docs = args.docs or (out_dir if args.quick else lb.DOCS_DIR)
    args.docs.mkdir(parents=True, exist_ok=True)
    json_path = args.docs / "lightcuts_whole_image.json"
    if args.report_only:
        (args.docs / "lightcuts_whole_image.md").write_text(report(json.loads(json_path.read_text())))
        return 0
    lb.ensure_lcrender(args.lcrender)
    runner = tools.Runner(args.lcrender, out_dir, args.nthreads, reuse=args.reuse)
    started = datetime.datetime.now()
    res = {"started": started.isoformat(timespec="seconds"),
           "command": " ".join(["python3 bench/lightcuts_whole_image.py"] + sys.argv[1:]),
           "machine": lb.machine_info(), "git": lb.git_info(), "nthreads": args.nthreads,
           "lcrender": str(args.lcrender), **size, "load_start": list(os.getloadavg()),
           "scenes": {}}
    try:
        for key in SCENE_KEYS:
            res["scenes"][key] = run_scene(tools, runner, key, size)
    except tools.BenchError as e:
        print(f"[lightcuts_whole_image] error: {e}", file=sys.stderr)
        return 2
    res["load_end"] = list(os.getloadavg())
    res["bench_seconds"] = (datetime.datetime.now() - started).total_seconds()
    json_path.write_text(json.dumps(res, indent=1))
    (args.docs / "lightcuts_whole_image.md").write_text(report(res))
    tools.log(f"done in {res['bench_seconds'] / 60:.1f} min; report {args.docs / 'lightcuts_whole_image.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
