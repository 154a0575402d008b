#!/usr/bin/env python3
"""Equal-time comparison of multidimensional lightcuts (mdlc) with the bundled path tracer, against a converged
path-traced reference (issue 21's last target).

    python3 bench/mdlc_equal_time.py [--res N] [--vpls N] [--mdlc-spp N] [--ref-spp N] [--scenes a,b] [--reuse]

Per scene:
  1. the reference: `path` at --ref-spp (default 4096), maxdepth 5 as the VPLs' (kept with --reuse);
  2. mdlc at its defaults with --vpls VPLs and --mdlc-spp samples per pixel: its render time T;
  3. `path` at the spp that takes about T (guessed from a short probe, corrected once from the guess's time);
  4. HDR-FLIP and the mean relative error of both against the reference (the emitters the camera sees directly are
     masked out of the relative error: both renderers draw them the same way).
Writes docs/bench/mdlc_equal_time.md and .json; images go to bench/out/mdlc-equal-time/. The times are those each
lcrender run reports (render_seconds, its pre-passes included), one after the other on this machine. Exit status 0
when everything ran, 2 when something could not run.
"""

import argparse
import json
import sys
import time
from pathlib import Path

BENCH_DIR = Path(__file__).resolve().parent
REPO_ROOT = BENCH_DIR.parent
sys.path.insert(0, str(BENCH_DIR))
import lightcuts_bench as lb  # noqa: E402  (venv, git and machine info, the VPL parameters)
import mdlc_bench  # noqa: E402  (the scenes)

PATH_SPEC = 'path "integer maxdepth" [5]'


def mdlc_spec(vpls):
    return f"mdlc {lb.vpl_params(vpls)}"


def compare(tools, test_exr, ref_rgb):
    import numpy as np
    img = tools.read_rgb(test_exr)
    hdr, ldr, _ = tools.flip_means(img, ref_rgb)
    lt, lr = tools.luminance(img), tools.luminance(ref_rgb)
    visible = lr < 0.9 * lr.max()  # emitters seen directly: the same in both, left out of the relative error
    rel = np.abs(lt - lr)[visible] / np.maximum(lr[visible], 1e-3 * lr.mean())
    return {"flip_hdr": hdr, "flip_ldr": ldr, "rel_error_mean": float(rel.mean()),
            "rel_error_p90": float(np.quantile(rel, 0.9)), "mean_luminance": float(lt.mean()),
            "reference_mean_luminance": float(lr.mean())}


def run_scene(tools, runner, key, args):
    scene = REPO_ROOT / mdlc_bench.SCENES[key]["file"]
    res = args.res
    ref = runner.render(f"{key}_reference", scene, PATH_SPEC, res, spp=args.ref_spp)
    ref_rgb = tools.read_rgb(ref["exr"])
    out = {"reference": {"spp": args.ref_spp, "seconds": ref["stats"]["render_seconds"]}}
    m = runner.render(f"{key}_mdlc", scene, mdlc_spec(args.vpls), res, spp=args.mdlc_spp)
    t_mdlc = m["stats"]["render_seconds"]
    out["mdlc"] = {"spp": args.mdlc_spp, "seconds": t_mdlc, "pairs": m["stats"].get("mean_pairs_per_pixel"),
                   **compare(tools, m["exr"], ref_rgb)}
    # The path tracer's spp for mdlc's time: a guess from a short probe (whose fixed costs make it high), then
    # one correction from the guess's own time.
    probe_spp = 16
    probe = runner.render(f"{key}_path_probe", scene, PATH_SPEC, res, spp=probe_spp, seed=1)
    spp = max(1, int(round(t_mdlc / probe["stats"]["render_seconds"] * probe_spp)))
    guess = runner.render(f"{key}_path_guess", scene, PATH_SPEC, res, spp=spp, seed=2)
    spp = max(1, int(round(spp * t_mdlc / guess["stats"]["render_seconds"])))
    p = runner.render(f"{key}_path_equal", scene, PATH_SPEC, res, spp=spp, seed=2)
    out["path"] = {"spp": spp, "seconds": p["stats"]["render_seconds"], **compare(tools, p["exr"], ref_rgb)}
    out["flip_ratio_path_over_mdlc"] = out["path"]["flip_hdr"] / max(out["mdlc"]["flip_hdr"], 1e-12)
    return out


def report(results, docs):
    cfg = results["config"]
    lines = ["# mdlc against the path tracer at equal time", "",
             f"Written by `{results['command']}` on {results['started']} ({results['machine']['cpu']}, "
             f"{results['machine']['cores']} cores), commit {results['git']['commit']}"
             + (" with modified files" if results["git"]["modified_tracked_files"] else "") + ".",
             f"{cfg['res']}x{cfg['res']}; mdlc at its defaults with {cfg['vpls']} VPLs and {cfg['mdlc_spp']} spp; "
             f"`{PATH_SPEC}` at the spp that takes mdlc's time; reference: the same path tracer at "
             f"{cfg['ref_spp']} spp. Lower is better; the relative error leaves out the emitters seen directly.", "",
             "| scene | method | spp | time | HDR-FLIP | LDR-FLIP | mean rel. error | p90 rel. error | mean / ref |",
             "|---|---|---|---|---|---|---|---|---|"]
    for key, r in results["scenes"].items():
        for name in ("mdlc", "path"):
            a = r[name]
            lines.append(f"| {key} | {name} | {a['spp']} | {a['seconds']:.1f} s | {a['flip_hdr']:.4f} | "
                         f"{a['flip_ldr']:.4f} | {100 * a['rel_error_mean']:.2f}% | {100 * a['rel_error_p90']:.2f}% | "
                         f"{a['mean_luminance'] / a['reference_mean_luminance']:.4f} |")
    lines += ["", "Reference renders: " + ", ".join(
        f"{k} {r['reference']['spp']} spp in {r['reference']['seconds']:.0f} s" for k, r in results["scenes"].items()),
        ""]
    (docs / "mdlc_equal_time.md").write_text("\n".join(lines))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--res", type=int, default=128)
    ap.add_argument("--vpls", type=int, default=100000)
    ap.add_argument("--mdlc-spp", type=int, default=16)
    ap.add_argument("--ref-spp", type=int, default=4096)
    ap.add_argument("--scenes", default="emitters,moving,cornell")
    lb.add_runner_args(ap, docs_default=lb.DOCS_DIR)
    args = ap.parse_args()
    if not args.no_venv:
        lb.ensure_venv_and_reexec(__file__)
    import lightcuts_tools as tools

    lb.ensure_lcrender(args.lcrender)
    runner = tools.Runner(args.lcrender, BENCH_DIR / "out" / "mdlc-equal-time", args.nthreads, reuse=args.reuse)
    started = time.time()
    results = lb.start_results("mdlc_equal_time.py", config={"res": args.res, "vpls": args.vpls,
                                                             "mdlc_spp": args.mdlc_spp, "ref_spp": args.ref_spp})
    try:
        for key in args.scenes.split(","):
            results["scenes"][key] = run_scene(tools, runner, key, args)
    except (tools.BenchError, KeyError) as e:
        print(f"[mdlc_equal_time] {e}", file=sys.stderr)
        return 2
    results["bench_seconds"] = time.time() - started
    args.docs.mkdir(parents=True, exist_ok=True)
    (args.docs / "mdlc_equal_time.json").write_text(json.dumps(results, indent=1))
    report(results, args.docs)
    print(f"[mdlc_equal_time] wrote {args.docs / 'mdlc_equal_time.md'} in {results['bench_seconds']:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
