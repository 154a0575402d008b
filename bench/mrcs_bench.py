#!/usr/bin/env python3
"""Matrix row-column sampling (mrcs) against the brute force over the same VPLs and gather points, and against
lightcuts at equal error (issue 23's targets).

    python3 bench/mrcs_bench.py [--res N] [--vpls N] [--scenes a,b] [--merge] [--quick] [--reuse] [--no-venv]

Per scene (the Cornell box, killeroo-simple):
  1. the reference: `vpl` with gatherscope image, which shades exactly mrcs's gather points (one camera sample per
     pixel); kept in bench/out/mrcs/ and reused while its settings (integrator, resolution, spp, scene, sampler in
     its stats JSON) are unchanged, since it costs vpls x pixels shadow rays;
  2. mrcs at its defaults, then as rows and columns vary (time against error);
  3. lightcuts (per sample, at the same VPLs and samples) at a ladder of maxerror;
  4. relative RMSE (of luminance, over the mean) and HDR-FLIP of every image against the reference, and the time
     each method needs to reach a given HDR-FLIP (log-log interpolation between its runs).
Writes docs/bench/mrcs.md, mrcs.json and the plot mrcs_time_vs_error.png (--quick: bench/out/mrcs-quick/report/).
The times are each lcrender run's render_seconds (VPL generation, trees, rows and clustering included), the runs
one after the other in this script. Exit status 0 when everything ran, 2 when something could not run.
"""

import argparse
import json
import math
import sys
import time
from pathlib import Path

BENCH_DIR = Path(__file__).resolve().parent
REPO_ROOT = BENCH_DIR.parent
sys.path.insert(0, str(BENCH_DIR))
import lightcuts_bench as lb  # noqa: E402  (venv, git and machine info, the VPL parameters)

SCENES = {
    "cornell": {"file": "scenes/cornell-box/scene-v4.pbrt", "label": "Cornell box (diffuse)"},
    "killeroo": {"file": "scenes/killeroos/killeroo-simple.pbrt", "label": "killeroo-simple (glossy, shadows)"},
}
MODES = {
    # (rows, columns, nearlights) ladders around the defaults: the paper's method (no local lights) at 600 and
    # 4,800 columns, then the columns, the rows and the local lights varied one at a time.
    "full": {"res": 512, "vpls": 100000, "defaults": (300, 4800, 64),
             "ladder": [(300, 600, 0), (300, 4800, 0), (300, 600, 64), (300, 1200, 64), (300, 2400, 64),
                        (100, 2400, 64), (900, 2400, 64), (300, 2400, 128)],
             "maxerror": [0.05, 0.02, 0.01]},
    "quick": {"res": 64, "vpls": 5000, "defaults": (300, 4800, 64), "ladder": [(300, 600, 0), (100, 600, 64)],
              "maxerror": [0.02]},
}
FLIP_TARGETS = [0.05, 0.03, 0.02, 0.01]


def mrcs_spec(vpls, rows=None, columns=None, nearlights=None):
    extra = (f' "integer rows" [{rows}]' if rows else "") + (f' "integer columns" [{columns}]' if columns else "")
    extra += f' "integer nearlights" [{nearlights}]' if nearlights is not None else ""
    return f"mrcs {lb.vpl_params(vpls)}{extra}"


def reference(tools, runner, key, scene, cfg):
    """vpl over mrcs's gather points, rendered once and reused while the settings its stats JSON records (the
    integrator's effective settings, resolution, spp, sampler and scene) are the ones asked for."""
    spec = f'vpl {lb.vpl_params(cfg["vpls"])} "string gatherscope" "image"'
    want = {"integrator_settings": f"vpl vpls {cfg['vpls']} maxdepth 5 mindist 0.01 vplseed 0 timeinstants 0 "
                                   "gatherscope image",
            "resolution": f"{cfg['res']}x{cfg['res']}", "spp": 1, "sampler": "paddedsobol"}
    name = f"{key}_vpl_reference"
    exr, stats = runner.out_dir / f"{name}.exr", runner.out_dir / f"{name}.json"
    if exr.exists() and stats.exists():
        st = json.loads(stats.read_text())
        same_scene = (REPO_ROOT / st.get("scene", "")).resolve() == Path(scene).resolve()
        if same_scene and all(st.get(k) == v for k, v in want.items()):
            tools.log(f"reusing {name} ({st['integrator_settings']}, {st['render_seconds']:.0f} s)")
            return {"exr": str(exr), "stats": st, "reused": True}
    run = runner.render(name, scene, spec, cfg["res"], spp=1)
    if any(run["stats"].get(k) != v for k, v in want.items()):
        raise tools.BenchError(f"{name}: the reference's settings are not {want}")
    return run


def scores(tools, exr, ref_rgb):
    """HDR-FLIP over the whole image; the relative errors over the pixels that do not see an emitter directly
    (luminance below half the image's largest: the same in every method, and in killeroo-simple 96% of the
    image's luminance, which would hide every other error)."""
    import numpy as np
    img = tools.read_rgb(exr)
    yt, yr = tools.luminance(img), tools.luminance(ref_rgb)
    hdr, _, _ = tools.flip_means(img, ref_rgb)
    lit = yr < 0.5 * yr.max()
    yt, yr = yt[lit], yr[lit]
    return {"rel_rmse": float(np.sqrt(np.mean((yt - yr) ** 2)) / yr.mean()), "flip_hdr": hdr,
            "mean_rel_diff": float((yt.mean() - yr.mean()) / yr.mean()),
            "within_2pct": float(np.mean(np.abs(yt - yr) <= 0.02 * np.maximum(yr, 1e-3 * yr.mean()))),
            "emitter_pixels": int((~lit).sum())}


def time_to_reach(runs, target, clock="seconds"):
    """Seconds (render or CPU) a method needs for HDR-FLIP <= target: log-log interpolation between the runs
    around it (None when none of its runs gets there; the fastest such run when the target is above all)."""
    pts = sorted((r[clock], r["flip_hdr"]) for r in runs)
    if not any(f <= target for _, f in pts):
        return None
    best = min(t for t, f in pts if f <= target)
    for (t0, f0), (t1, f1) in zip(pts, pts[1:]):
        if f0 > target >= f1 and f0 > f1 and t1 > t0:
            s = (math.log(target) - math.log(f0)) / (math.log(f1) - math.log(f0))
            best = min(best, math.exp(math.log(t0) + s * (math.log(t1) - math.log(t0))))
    return best


def run_scene(tools, runner, key, cfg):
    scene = REPO_ROOT / SCENES[key]["file"]
    ref = reference(tools, runner, key, scene, cfg)
    ref_rgb = tools.read_rgb(ref["exr"])
    out = {"reference": {"seconds": ref["stats"]["render_seconds"], "shadow_rays": ref["stats"]["shadow_rays"],
                         "reused": bool(ref.get("reused"))}, "mrcs": [], "lightcuts": []}
    for rows, columns, near in [cfg["defaults"]] + cfg["ladder"]:
        default = (rows, columns, near) == cfg["defaults"]
        spec = mrcs_spec(cfg["vpls"]) if default else mrcs_spec(cfg["vpls"], rows, columns, near)
        r = runner.render(f"{key}_mrcs_r{rows}_c{columns}_n{near}", scene, spec, cfg["res"])
        st = r["stats"]
        if default and st["integrator_settings"].split()[-6:] != ["rows", str(rows), "columns", str(columns),
                                                                   "nearlights", str(near)]:
            raise tools.BenchError(f"mrcs's defaults are not {cfg['defaults']}: {st['integrator_settings']}")
        out["mrcs"].append({"rows": rows, "columns": columns, "nearlights": near, "default": default,
                            "seconds": st["render_seconds"], "cpu_seconds": r["cpu_seconds"],
                            "near_radius": st["near_light_radius"],
                            "near_rays_per_point": st["near_light_shadow_rays"] / max(1, st["shading_points"]),
                            "near_seconds": st["near_light_seconds"],
                            "clusters": st["columns"], "zero_columns": st["zero_columns"],
                            "reduced_matrix_seconds": st["reduced_matrix_seconds"],
                            "clustering_seconds": st["clustering_seconds"], "columns_seconds": st["columns_seconds"],
                            "shadow_rays": st["shadow_rays"], **scores(tools, r["exr"], ref_rgb)})
    for maxerror in cfg["maxerror"]:
        spec = f'lightcuts {lb.vpl_params(cfg["vpls"])} "float maxerror" [{maxerror}]'
        r = runner.render(f"{key}_lightcuts_e{maxerror}", scene, spec, cfg["res"])
        st = r["stats"]
        out["lightcuts"].append({"maxerror": maxerror, "seconds": st["render_seconds"], "cpu_seconds": r["cpu_seconds"],
                                 "mean_cut_size": st.get("mean_cut_size"), "shadow_rays": st["shadow_rays"],
                                 **scores(tools, r["exr"], ref_rgb)})
    out["equal_flip"] = {str(f): {f"{m}_{clock}": time_to_reach(out[m], f, clock) for m in ("mrcs", "lightcuts")
                                  for clock in ("seconds", "cpu_seconds")} for f in FLIP_TARGETS}
    return out


def plot(results, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    keys = list(results["scenes"])
    fig, axes = plt.subplots(1, len(keys), figsize=(6 * len(keys), 4.2), squeeze=False)
    for ax, key in zip(axes[0], keys):
        s = results["scenes"][key]
        rows0, _, near0 = results["config"]["defaults"]
        cols = [r for r in s["mrcs"] if r["rows"] == rows0 and r["nearlights"] == near0]
        cols.sort(key=lambda r: r["columns"])
        ax.plot([r["seconds"] for r in cols], [r["flip_hdr"] for r in cols], "o-",
                label=f"mrcs, {rows0} rows, nearlights {near0}, columns vary")
        for r in s["mrcs"]:
            ax.annotate(f"{r['rows']}x{r['columns']}/{r['nearlights']}", (r["seconds"], r["flip_hdr"]), fontsize=7)
        other = [r for r in s["mrcs"] if r not in cols]
        ax.plot([r["seconds"] for r in other], [r["flip_hdr"] for r in other], "s", label="mrcs, other rows, columns or local lights")
        lc = sorted(s["lightcuts"], key=lambda r: r["seconds"])
        ax.plot([r["seconds"] for r in lc], [r["flip_hdr"] for r in lc], "^-", label="lightcuts, maxerror varies")
        for r in lc:
            ax.annotate(f"{r['maxerror']}", (r["seconds"], r["flip_hdr"]), fontsize=7)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("render seconds (2 threads)")
        ax.set_ylabel("HDR-FLIP against vpl (same VPLs)")
        ax.set_title(SCENES[key]["label"])
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def fmt(v, spec=".3f"):
    return "not reached" if v is None else format(v, spec)


def report(results, docs):
    cfg = results["config"]
    lines = ["# mrcs bench", "",
             f"`{results['command']}` at commit {results['git']['commit'][:10]}, {results['started']}, "
             f"{results['machine'].get('cores', '?')} cores ({results['machine'].get('cpu', '?')}). "
             f"{cfg['res']}x{cfg['res']}, one sample per pixel, "
             f"{cfg['vpls']:,} VPLs; errors against `vpl` with gatherscope image (the same VPLs and gather "
             "points). Relative RMSE (of luminance, over the reference's mean), within 2% and the mean's "
             "difference leave out the pixels that see an emitter (luminance above half the largest: "
             "the same in every method). Times: render_seconds.", ""]
    for key, s in results["scenes"].items():
        ref = s["reference"]
        lines += [f"## {SCENES[key]['label']}", "",
                  f"Reference: vpl, {ref['shadow_rays']:.3g} shadow rays, {ref['seconds']:.0f} s.", "",
                  "| method | rows | columns | nearlights (rays/point) | seconds | CPU s | rows s | clustering s "
                  "| columns s | near s | rel. RMSE | HDR-FLIP | within 2% | mean diff |",
                  "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in s["mrcs"]:
            lines.append(f"| mrcs{' (defaults)' if r['default'] else ''} | {r['rows']} | {r['columns']} | "
                         f"{r['nearlights']} ({r['near_rays_per_point']:.0f}) | "
                         f"{r['seconds']:.1f} | {r['cpu_seconds']:.0f} | {r['reduced_matrix_seconds']:.1f} | "
                         f"{r['clustering_seconds']:.1f} | "
                         f"{r['columns_seconds']:.1f} | {r['near_seconds']:.1f} | {r['rel_rmse']:.4f} | "
                         f"{r['flip_hdr']:.4f} | {100 * r['within_2pct']:.1f}% | {100 * r['mean_rel_diff']:+.2f}% |")
        for r in s["lightcuts"]:
            lines.append(f"| lightcuts maxerror {r['maxerror']} (cut {r['mean_cut_size']:.0f}) | | | | "
                         f"{r['seconds']:.1f} | {r['cpu_seconds']:.0f} | | | | | {r['rel_rmse']:.4f} | "
                         f"{r['flip_hdr']:.4f} | {100 * r['within_2pct']:.1f}% | {100 * r['mean_rel_diff']:+.2f}% |")
        lines += ["", "Seconds to reach an HDR-FLIP (log-log interpolation between runs), render time and CPU time "
                  "(this machine is shared: CPU time is the steadier of the two):", "",
                  "| HDR-FLIP | mrcs render s | lightcuts render s | mrcs CPU s | lightcuts CPU s |",
                  "|---|---|---|---|---|"]
        for f, t in s["equal_flip"].items():
            lines.append(f"| {f} | {fmt(t['mrcs_seconds'], '.1f')} | {fmt(t['lightcuts_seconds'], '.1f')} | "
                         f"{fmt(t['mrcs_cpu_seconds'], '.1f')} | {fmt(t['lightcuts_cpu_seconds'], '.1f')} |")
        lines.append("")
    lines += ["![time against error](mrcs_time_vs_error.png)", ""]
    (docs / "mrcs.md").write_text("\n".join(lines))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="small resolution and counts: a smoke test")
    ap.add_argument("--res", type=int, help="film resolution (default: the mode's)")
    ap.add_argument("--vpls", type=int, help="VPL count (default: the mode's)")
    ap.add_argument("--scenes", default=",".join(SCENES), help="comma-separated: " + ", ".join(SCENES))
    ap.add_argument("--merge", action="store_true",
                    help="keep the other scenes of the existing mrcs.json (same resolution and VPLs) in the report")
    lb.add_runner_args(ap)
    args = ap.parse_args()
    tools, cfg, docs, runner = lb.open_mode_bench(args, __file__, MODES, "mrcs")
    mode = "quick" if args.quick else "full"
    started = time.time()
    results = lb.start_results("mrcs_bench.py", mode=mode, config=cfg)
    try:
        for key in args.scenes.split(","):
            results["scenes"][key] = run_scene(tools, runner, key, cfg)
    except (tools.BenchError, KeyError) as e:
        print(f"[mrcs_bench] {e}", file=sys.stderr)
        return 2
    results["bench_seconds"] = time.time() - started
    error = lb.merge_previous_scenes(results, docs / "mrcs.json") if args.merge else None
    if error:
        print(f"[mrcs_bench] {error}", file=sys.stderr)
        return 2
    (docs / "mrcs.json").write_text(json.dumps(results, indent=1))
    plot(results, docs / "mrcs_time_vs_error.png")
    report(results, docs)
    print(f"[mrcs_bench] wrote {docs / 'mrcs.md'} in {results['bench_seconds']:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
