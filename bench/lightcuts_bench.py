#!/usr/bin/env python3
"""Benchmarks the lightcuts integrator against the brute-force VPL integrator and the path tracer.

    python3 bench/lightcuts_bench.py [--quick] [--reuse] [--report-only]

Measures on the Cornell box and the killeroo scene: accuracy and speed of lightcuts against `vpl` on the same VPLs
and the same pixels (a crop window), the bias of the VPL image against `path`, time against maxerror, scaling
with the VPL count (Cornell box) and the two tree builders. Writes docs/bench/lightcuts.md, lightcuts.json and
the plots; images and stats of every render go to bench/out/lightcuts[-quick]/.

Creates bench/.venv on first use (like bench/mitsuba_compare.py), installs bench/requirements-lightcuts.txt into
it when missing and re-runs itself inside it. Exit status 0 when everything ran (whatever the verdicts), 2 when
something could not run.
"""

import argparse
import datetime
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

BENCH_DIR = Path(__file__).resolve().parent
REPO_ROOT = BENCH_DIR.parent
VENV_DIR = BENCH_DIR / ".venv"
REQUIREMENTS = BENCH_DIR / "requirements-lightcuts.txt"
STAMP = VENV_DIR / ".requirements-lightcuts-installed"
DOCS_DIR = REPO_ROOT / "docs" / "bench"
LCRENDER = REPO_ROOT / "build" / "release" / "host" / "lcrender"

# Crops are given by their centre (fractions of the film) so that --quick uses the same part of the image.
# Cornell box: the tall box's lit face, the back wall and the short box's top edge and front (shadow boundaries
# and a corner). Killeroos: the green killeroo's legs, its shadow on the floor and the red killeroo's head.
# emitter_threshold: a pixel with a channel above it is the visible light (lit surfaces stay below 1 in both).
SCENES = {
    "cornell": {"file": "scenes/cornell-box/scene-v4.pbrt", "label": "Cornell box (diffuse)",
                "crop_center": (0.5, 0.6875), "emitter_threshold": 2.0},
    "killeroo": {"file": "scenes/killeroos/killeroo-simple.pbrt", "label": "Killeroos (coated diffuse)",
                 "crop_center": (0.5, 0.59375), "emitter_threshold": 2.0},
    "gold": {"file": "scenes/killeroos/killeroo-coated-gold.pbrt", "label": "Killeroos (coated conductor)",
             "crop_center": (0.5, 0.59375), "emitter_threshold": 2.0},
}

MODES = {
    "full": {
        "res": 512, "vpls": 100000, "crop": 96, "maxerrors": [0.005, 0.0075, 0.01, 0.02, 0.05],
        "bias_res": 128, "path_spp_each": 512, "path_maxdepth": 5,
        "scaling_res": 256, "scaling_counts": [1000, 10000, 100000, 1000000], "scaling_vpl_counts": [1000, 10000],
        "bottomup_build_counts": [1000000], "timing_repeats": 2, "treeseeds": [0, 1, 2, 3, 4], "adaptiveshadow": [0.1, 0.3],
        "decomp_res": 64, "decomp_vpls": 20000, "decomp_path_spp_each": 128, "decomp_depths": [1, 2, 3],
    },
    "quick": {
        "res": 128, "vpls": 10000, "crop": 32, "maxerrors": [0.005, 0.01, 0.02, 0.05],
        "bias_res": 64, "path_spp_each": 64, "path_maxdepth": 5,
        "scaling_res": 64, "scaling_counts": [1000, 10000, 100000], "scaling_vpl_counts": [1000],
        "bottomup_build_counts": [], "timing_repeats": 1, "treeseeds": [0], "adaptiveshadow": [0.3],
        "decomp_res": 32, "decomp_vpls": 5000, "decomp_path_spp_each": 64, "decomp_depths": [1, 2],
    },
}
DEFAULT_MAXERROR = 0.02
DEFAULT_BUILDER = "bottomup"  # lightcuts' default treebuilder
OTHER_BUILDER = "topdown"


# ---------------------------------------------------------------------------------------------------------------
# Environment


def in_bench_venv():
    return Path(sys.prefix).resolve() == VENV_DIR.resolve()


def venv_python():
    return VENV_DIR / "bin" / "python"


def ensure_venv_and_reexec(script=None):
    """Creates bench/.venv if needed, installs requirements-lightcuts.txt when not yet installed, re-executes
    `script` (default: this file) inside it with the same arguments."""
    req_text = REQUIREMENTS.read_text() + (BENCH_DIR / "requirements.txt").read_text()
    if in_bench_venv() and STAMP.exists() and STAMP.read_text() == req_text:
        return
    if not venv_python().exists():
        print(f"[lightcuts_bench] creating virtual environment {VENV_DIR}", flush=True)
        subprocess.run([sys.executable, "-m", "venv", str(VENV_DIR)], check=True)
    if not STAMP.exists() or STAMP.read_text() != req_text:
        print(f"[lightcuts_bench] installing {REQUIREMENTS.name} into {VENV_DIR}", flush=True)
        subprocess.run([str(venv_python()), "-m", "pip", "install", "-q", "-r", str(REQUIREMENTS)], check=True)
        STAMP.write_text(req_text)
    os.execv(str(venv_python()), [str(venv_python()), str(Path(script or __file__).resolve())] + sys.argv[1:])


def ensure_lcrender(path):
    """Builds the release binary with scripts/setup.sh when it is missing."""
    if path.exists():
        return
    print(f"[lightcuts_bench] {path} missing: running scripts/setup.sh release", flush=True)
    r = subprocess.run(["bash", str(REPO_ROOT / "scripts" / "setup.sh"), "release"], cwd=REPO_ROOT)
    if r.returncode != 0 or not path.exists():
        raise SystemExit(f"[lightcuts_bench] build failed (exit {r.returncode}); {path} not there")


def git_info():
    def git(*args):
        r = subprocess.run(["git", *args], cwd=REPO_ROOT, capture_output=True, text=True)
        return r.stdout.strip() if r.returncode == 0 else None

    # The bench's own outputs (docs/bench/) do not count: an earlier run leaves them modified.
    dirty = git("status", "--porcelain", "--untracked-files=no", "--", ".", ":(exclude)docs/bench")
    return {"commit": git("rev-parse", "HEAD"), "modified_tracked_files": len(dirty.splitlines()) if dirty else 0}


def add_runner_args(ap, docs_default=None):
    """The options every lcrender-driving bench shares: --reuse, --lcrender, --nthreads, --docs, --no-venv."""
    ap.add_argument("--reuse", action="store_true", help="reuse renders whose command and binary are unchanged")
    ap.add_argument("--lcrender", type=Path, default=LCRENDER)
    ap.add_argument("--nthreads", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--docs", type=Path, default=docs_default)
    ap.add_argument("--no-venv", action="store_true", help="use the current python as is")


def open_mode_bench(args, script, modes, name):
    """For a bench with --quick, --res and --vpls (and add_runner_args): re-executes `script` in bench/.venv, then
    returns lightcuts_tools, the mode's config (res and vpls from the arguments when given), the report folder
    (--docs, else docs/bench/, or bench/out/NAME-quick/report/ with --quick) and a Runner writing to
    bench/out/NAME[-quick]/."""
    if not args.no_venv:
        ensure_venv_and_reexec(script)
    import lightcuts_tools as tools

    cfg = dict(modes["quick" if args.quick else "full"])
    cfg["res"] = args.res or cfg["res"]
    cfg["vpls"] = args.vpls or cfg["vpls"]
    out_dir = BENCH_DIR / "out" / (f"{name}-quick" if args.quick else name)
    docs = args.docs or (out_dir / "report" if args.quick else DOCS_DIR)
    docs.mkdir(parents=True, exist_ok=True)
    ensure_lcrender(args.lcrender)
    return tools, cfg, docs, tools.Runner(args.lcrender, out_dir, args.nthreads, reuse=args.reuse)


def merge_previous_scenes(results, path):
    """--merge: the scenes of the report at `path` that this run did not measure join results, each scene keeping
    the commit and command it was measured with. Returns an error message when that report has another
    resolution or VPL count (nothing merged), else None."""
    if not path.exists():
        return None
    old = json.loads(path.read_text())
    if (old["config"]["res"], old["config"]["vpls"]) != (results["config"]["res"], results["config"]["vpls"]):
        return f"--merge: {path} has another resolution or VPL count"
    kept = {k: v for k, v in old["scenes"].items() if k not in results["scenes"]}
    for key in results["scenes"]:
        results["scenes"][key]["measured"] = {"commit": results["git"]["commit"], "command": results["command"]}
    for v in kept.values():
        v.setdefault("measured", {"commit": old["git"]["commit"], "command": old["command"]})
    results["scenes"] = {**kept, **results["scenes"]}
    return None


def start_results(script, **fields):
    """A results dict that records when, how, at which commit and on what machine the bench ran."""
    return {**fields, "started": datetime.datetime.now().isoformat(timespec="seconds"),
            "command": " ".join([f"python3 bench/{script}"] + sys.argv[1:]), "git": git_info(),
            "machine": machine_info(), "scenes": {}}


def machine_info():
    cpu = "?"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "platform": platform.platform(), "python": platform.python_version()}


# ---------------------------------------------------------------------------------------------------------------
# Integrator specs


def vpl_params(vpls, maxdepth=5):
    return f'"integer vpls" [{vpls}] "integer maxdepth" [{maxdepth}] "float mindist" [0.01] "integer vplseed" [0]'


def vpl_spec(vpls, maxdepth=5):
    return f"vpl {vpl_params(vpls, maxdepth)}"


def lc_spec(vpls, maxerror=DEFAULT_MAXERROR, treebuilder=DEFAULT_BUILDER, treeseed=None, adaptiveshadow=None,
            representative=None, penumbrascale=None, estimatelevels=None):
    seed = f' "integer treeseed" [{treeseed}]' if treeseed is not None else ""
    if representative is not None:
        seed += f' "string representative" "{representative}"'
    if adaptiveshadow is not None:
        seed += f' "float adaptiveshadow" [{adaptiveshadow}]'
    if penumbrascale is not None:
        seed += f' "float penumbrascale" [{penumbrascale}]'
    if estimatelevels is not None:
        seed += f' "integer estimatelevels" [{estimatelevels}]'
    return (f'lightcuts {vpl_params(vpls)} "float maxerror" [{maxerror}] "integer maxcutsize" [{MAXCUTSIZE}] '
            f'"float minerror" [1e-4] "string treebuilder" "{treebuilder}"{seed}')


# ---------------------------------------------------------------------------------------------------------------
# Experiments


MAXCUTSIZE = 1000


def accuracy_vs_vpl(tools, run, ref_rgb):
    lc = tools.read_channels(run["exr"], ["R", "G", "B", "lightcuts.errorbound", "lightcuts.cutsize"])
    st, maps = tools.accuracy(lc[..., :3], ref_rgb, errorbound=lc[..., 3])
    # Pixels whose cut stopped at maxcutsize rather than at the error criterion (1000 is exact in half floats).
    capped = lc[..., 4] >= MAXCUTSIZE - 0.5
    st["share_at_maxcutsize"] = float(capped.mean())
    over = maps["rel"] > tools.PIXEL_TOLERANCE
    st["share_of_over_2pct_at_maxcutsize"] = float(capped[over].mean()) if over.any() else None
    return st, maps, lc[..., :3]


def experiment_crops(tools, runner, cfg, key, scene, figs):
    """Sections 1, 3 and 5 on one scene's crop: vpl reference, the maxerror sweep, both tree builders."""
    res, vpls = cfg["res"], cfg["vpls"]
    crop = tools.crop_window(res, scene["crop_center"], cfg["crop"])
    px = tools.crop_pixels(res, crop)
    ref = runner.render(f"{key}_crop_vpl", scene["path"], vpl_spec(vpls), res, crop=crop)
    ref_rgb = tools.read_rgb(ref["exr"])
    if ref_rgb.shape[:2] != (px[3] - px[2], px[1] - px[0]):
        raise tools.BenchError(f"crop image is {ref_rgb.shape[:2]}, expected pixels {px}")
    out = {"crop_fractions": list(crop), "crop_pixels": list(px), "vpl": tools.run_summary(ref), "sweep": [],
           "builders": {}}
    for me in cfg["maxerrors"]:
        run = runner.render(f"{key}_crop_lc_me{me}", scene["path"], lc_spec(vpls, me), res, crop=crop,
                            repeat=cfg["timing_repeats"])
        st, maps, img = accuracy_vs_vpl(tools, run, ref_rgb)
        row = {"maxerror": me, **tools.run_summary(run), "accuracy": st}
        row["speedup_render"] = ref["stats"]["render_seconds"] / run["stats"]["render_seconds"]
        row["speedup_cpu"] = ref["cpu_seconds"] / run["cpu_seconds"]
        row["speedup_shading"] = out["vpl"]["shading_seconds"] / row["shading_seconds"]
        out["sweep"].append(row)
        if me == DEFAULT_MAXERROR:
            out["builders"][DEFAULT_BUILDER] = row
            figs[key] = {"vpl": ref_rgb, "lc": img, **maps}
    run = runner.render(f"{key}_crop_lc_{OTHER_BUILDER}", scene["path"],
                        lc_spec(vpls, DEFAULT_MAXERROR, OTHER_BUILDER), res, crop=crop, repeat=cfg["timing_repeats"])
    st, _, _ = accuracy_vs_vpl(tools, run, ref_rgb)
    row = {"maxerror": DEFAULT_MAXERROR, **tools.run_summary(run), "accuracy": st}
    row["speedup_render"] = ref["stats"]["render_seconds"] / run["stats"]["render_seconds"]
    out["builders"][OTHER_BUILDER] = row
    # The same VPLs and tree with the paper's random representatives (treeseed): how much the accuracy depends
    # on their draw, against the default central ones.
    out["treeseeds"] = []
    for ts in cfg["treeseeds"]:
        run = runner.render(f"{key}_crop_lc_random{ts}", scene["path"],
                            lc_spec(vpls, DEFAULT_MAXERROR, DEFAULT_BUILDER, ts, representative="random"), res,
                            crop=crop)
        st, _, _ = accuracy_vs_vpl(tools, run, ref_rgb)
        out["treeseeds"].append({"treeseed": ts, "accuracy": st})
    # Ward-style adaptive shadow testing on and off (off is the default row).
    out["adaptiveshadow"] = []
    for f in cfg.get("adaptiveshadow", []):
        run = runner.render(f"{key}_crop_lc_adaptive{f}", scene["path"],
                            lc_spec(vpls, DEFAULT_MAXERROR, DEFAULT_BUILDER, None, f), res, crop=crop,
                            repeat=cfg["timing_repeats"])
        st, _, _ = accuracy_vs_vpl(tools, run, ref_rgb)
        row = {"adaptiveshadow": f, **tools.run_summary(run), "accuracy": st,
               "shadow_rays_skipped": run["stats"].get("shadow_rays_skipped", 0)}
        row["speedup_render"] = ref["stats"]["render_seconds"] / run["stats"]["render_seconds"]
        out["adaptiveshadow"].append(row)
    return out


def experiment_full(tools, runner, cfg, key, scene, figs):
    run = runner.render(f"{key}_full_lc", scene["path"], lc_spec(cfg["vpls"]), cfg["res"])
    figs[key]["full"] = tools.read_rgb(run["exr"])
    cut = tools.read_channels(run["exr"], ["lightcuts.cutsize"])[..., 0]
    figs[key]["full_cutsize"] = cut
    return {**tools.run_summary(run), "share_at_maxcutsize": float((cut >= MAXCUTSIZE - 0.5).mean())}


def experiment_bias(tools, runner, cfg, key, scene, figs):
    """Section 2: VPL (brute force) and lightcuts images against path tracing at a reduced resolution."""
    res = cfg["bias_res"]
    spec = f'path "integer maxdepth" [{cfg["path_maxdepth"]}]'
    p1 = runner.render(f"{key}_bias_path_s1", scene["path"], spec, res, spp=cfg["path_spp_each"], seed=1)
    p2 = runner.render(f"{key}_bias_path_s2", scene["path"], spec, res, spp=cfg["path_spp_each"], seed=2)
    v = runner.render(f"{key}_bias_vpl", scene["path"], vpl_spec(cfg["vpls"]), res)
    lc = runner.render(f"{key}_bias_lc", scene["path"], lc_spec(cfg["vpls"]), res)
    i1, i2, iv, il = (tools.read_rgb(r["exr"]) for r in (p1, p2, v, lc))
    sv, mv = tools.bias_stats(iv, i1, i2, scene["emitter_threshold"])
    sl, _ = tools.bias_stats(il, i1, i2, scene["emitter_threshold"])
    figs[key]["bias"] = {"path": 0.5 * (i1 + i2), "vpl": iv, **mv}
    return {"res": res, "path_spp": 2 * cfg["path_spp_each"], "path_spec": spec,
            "path_runs": [tools.run_summary(p1), tools.run_summary(p2)], "vpl_run": tools.run_summary(v),
            "lc_run": tools.run_summary(lc), "vpl_vs_path": sv, "lc_vs_path": sl}


def experiment_bias_by_depth(tools, runner, cfg, key, scene):
    """Section 2b: vpl against path with the same maxdepth 1, 2, ...: which bounce the VPL image loses."""
    res, rows = cfg["decomp_res"], []
    for d in cfg["decomp_depths"]:
        spec = f'path "integer maxdepth" [{d}]'
        p1 = runner.render(f"{key}_depth{d}_path_s1", scene["path"], spec, res, spp=cfg["decomp_path_spp_each"],
                           seed=1)
        p2 = runner.render(f"{key}_depth{d}_path_s2", scene["path"], spec, res, spp=cfg["decomp_path_spp_each"],
                           seed=2)
        v = runner.render(f"{key}_depth{d}_vpl", scene["path"], vpl_spec(cfg["decomp_vpls"], d), res)
        st, _ = tools.bias_stats(*(tools.read_rgb(r["exr"]) for r in (v, p1, p2)), scene["emitter_threshold"])
        rows.append({"maxdepth": d, **st})
    return {"res": res, "vpls": cfg["decomp_vpls"], "path_spp": 2 * cfg["decomp_path_spp_each"], "rows": rows}


def experiment_scaling(tools, runner, cfg, scene):
    """Section 4: lightcuts at every VPL count on the whole (smaller) Cornell image; vpl at the small counts."""
    res = cfg["scaling_res"]
    rows = []
    for n in cfg["scaling_counts"]:
        run = runner.render(f"cornell_scaling_lc_{n}", scene["path"], lc_spec(n), res,
                            repeat=cfg["timing_repeats"])
        row = tools.run_summary(run)
        if n in cfg["scaling_vpl_counts"]:
            ref = runner.render(f"cornell_scaling_vpl_{n}", scene["path"], vpl_spec(n), res)
            st, _, _ = accuracy_vs_vpl(tools, run, tools.read_rgb(ref["exr"]))
            row["vpl"] = tools.run_summary(ref)
            row["accuracy"] = st
            row["speedup_render"] = ref["stats"]["render_seconds"] / run["stats"]["render_seconds"]
        rows.append(row)
    return {"res": res, "rows": rows}


def experiment_bottomup_build(tools, runner, cfg, scene):
    """Tree build time of the bottom-up builder at large counts, on a 4x4-pixel crop (only the build matters)."""
    rows = []
    res = cfg["scaling_res"]
    crop = tools.crop_window(res, (0.5, 0.5), 4)
    for n in cfg["bottomup_build_counts"]:
        for tb in ("topdown", "bottomup"):
            run = runner.render(f"cornell_build_{tb}_{n}", scene["path"], lc_spec(n, DEFAULT_MAXERROR, tb), res,
                                crop=crop)
            rows.append({"treebuilder": tb, **tools.run_summary(run)})
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="small resolutions and counts: a smoke test")
    ap.add_argument("--reuse", action="store_true",
                    help="reuse renders whose command and binary are unchanged (their recorded times too)")
    ap.add_argument("--report-only", action="store_true", help="rewrite the report from the saved JSON")
    ap.add_argument("--lcrender", type=Path, default=LCRENDER)
    ap.add_argument("--nthreads", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--docs", type=Path, default=None, help="report folder (default docs/bench, quick: "
                                                           "bench/out/lightcuts-quick/report)")
    ap.add_argument("--no-venv", action="store_true", help="use the current python as is")
    args = ap.parse_args()
    if not args.no_venv:
        ensure_venv_and_reexec()
    sys.path.insert(0, str(BENCH_DIR))
    import lightcuts_report as report
    import lightcuts_tools as tools

    mode = "quick" if args.quick else "full"
    out_dir = BENCH_DIR / "out" / ("lightcuts-quick" if args.quick else "lightcuts")
    docs = args.docs or (out_dir / "report" if args.quick else DOCS_DIR)
    docs.mkdir(parents=True, exist_ok=True)
    json_path = docs / "lightcuts.json"
    if args.report_only:
        report.write_all(json.loads(json_path.read_text()), None, docs)
        return 0

    cfg = MODES[mode]
    ensure_lcrender(args.lcrender)
    runner = tools.Runner(args.lcrender, out_dir, args.nthreads, reuse=args.reuse)
    started = time.time()
    res = {
        "mode": mode, "config": cfg, "default_maxerror": DEFAULT_MAXERROR, "default_builder": DEFAULT_BUILDER,
        "started": datetime.datetime.now().isoformat(timespec="seconds"),
        "command": " ".join(["python3 bench/lightcuts_bench.py"] + sys.argv[1:]),
        "machine": machine_info(), "git": git_info(), "nthreads": args.nthreads,
        "lcrender": str(args.lcrender), "lcrender_mtime": datetime.datetime.fromtimestamp(
            args.lcrender.stat().st_mtime).isoformat(timespec="seconds"),
        "load_start": list(os.getloadavg()), "scenes": {},
        "eps_of_mean": tools.EPS_OF_MEAN, "pixel_tolerance": tools.PIXEL_TOLERANCE,
    }
    figs = {}
    try:
        for key, sc in SCENES.items():
            scene = {**sc, "path": REPO_ROOT / sc["file"]}
            r = res["scenes"][key] = {"label": sc["label"], "file": sc["file"]}
            r["crop"] = experiment_crops(tools, runner, cfg, key, scene, figs)
            r["full"] = experiment_full(tools, runner, cfg, key, scene, figs)
            r["bias"] = experiment_bias(tools, runner, cfg, key, scene, figs)
            r["bias_by_depth"] = experiment_bias_by_depth(tools, runner, cfg, key, scene)
        cornell = {**SCENES["cornell"], "path": REPO_ROOT / SCENES["cornell"]["file"]}
        res["scaling"] = experiment_scaling(tools, runner, cfg, cornell)
        res["bottomup_build"] = experiment_bottomup_build(tools, runner, cfg, cornell)
    except tools.BenchError as e:
        print(f"[lightcuts_bench] error: {e}", file=sys.stderr)
        return 2
    res["load_end"] = list(os.getloadavg())
    res["run_loads"] = [[r["load_before"], r["load_after"]] for r in runner.runs]
    res["bench_seconds"] = time.time() - started
    res["render_wall_total_seconds"] = sum(r["wall_seconds"] for r in runner.runs)
    res["renders"] = len(runner.runs)
    res["reused_renders"] = sum(1 for r in runner.runs if r.get("reused"))
    json_path.write_text(json.dumps(res, indent=1))
    report.write_all(res, figs, docs)
    tools.log(f"done in {res['bench_seconds'] / 60:.1f} min; report {docs / 'lightcuts.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
