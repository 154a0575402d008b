#!/usr/bin/env python3
"""Benchmarks multidimensional lightcuts (mdlc) against per-sample lightcuts and the brute force over the same
gather points.

    python3 bench/mdlc_bench.py [--quick] [--res N] [--vpls N] [--scenes a,b] [--merge] [--reuse] [--no-venv]

Per scene (the Cornell box, killeroo-gold, the depth-of-field killeroo, the many-emitter room, killeroo-moving):
  1. cost against gather points per pixel: mdlc on the whole image at 1, 4, 16, 64, 256 spp (render time, pairs,
     shadow rays per pixel, the share of refinements that split the gather side);
  2. at 64 spp, on a crop: mdlc and lightcuts (per sample, its defaults) against vpl with gatherscope pixel (the
     same gather points and VPLs): share of pixels within 2%, p99 error, HDR-FLIP, pixels outside mdlc's
     error-bound AOV, and the render times of both on a larger crop (the speed-up).
Writes docs/bench/mdlc.md and mdlc.json (--quick: bench/out/mdlc-quick/report/), and the plot mdlc_scaling.png;
images and stats of every render go to bench/out/mdlc[-quick]/. Uses bench/.venv as bench/lightcuts_bench.py
does (created on first use). Exit status 0 when everything ran, 2 when something could not run.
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

SCENES = {
    "cornell": {"file": "scenes/cornell-box/scene-v4.pbrt", "label": "Cornell box (diffuse)",
                "crop_center": (0.5, 0.6875)},
    "gold": {"file": "scenes/killeroos/killeroo-gold.pbrt", "label": "killeroo-gold (mirror, textured floor)",
             "crop_center": (0.5, 0.59375)},
    "dof": {"file": "scenes/killeroos/killeroo-dof.pbrt", "label": "killeroo-dof (thin lens, coated conductor)",
            "crop_center": (0.5, 0.59375)},
    "emitters": {"file": "scenes/many-emitters/many-emitters.pbrt", "label": "many-emitters (8,192 emitters)",
                 "crop_center": (0.5, 0.75)},
    # Motion blur: 16 time instants (the default for a moving scene), each with vpls / 16 VPLs.
    "moving": {"file": "scenes/killeroos/killeroo-moving.pbrt", "label": "killeroo-moving (motion blur)",
               "crop_center": (0.5, 0.5)},
}
MODES = {
    # The issue's size: 512x512, 100k VPLs. vpl costs (pixels x spp x VPLs) rays, so its crop stays small.
    "full": {"res": 512, "vpls": 100000, "spps": [1, 4, 16, 64, 256], "compare_spp": 64, "accuracy_crop": 16,
             "speed_crop": 128},
    "quick": {"res": 64, "vpls": 3000, "spps": [1, 4, 16], "compare_spp": 16, "accuracy_crop": 16,
              "speed_crop": 32},
}


def mdlc_spec(vpls, extra=""):
    return f"mdlc {lb.vpl_params(vpls)}{extra}"


def lightcuts_spec(vpls):
    return f"lightcuts {lb.vpl_params(vpls)}"


def scaling(runner, cfg, key, scene):
    rows = []
    for spp in cfg["spps"]:
        run = runner.render(f"{key}_mdlc_spp{spp}", scene, mdlc_spec(cfg["vpls"]), cfg["res"], spp=spp)
        st = run["stats"]
        rows.append({"spp": spp, "render_seconds": st["render_seconds"], "pairs": st["mean_pairs_per_pixel"],
                     "shadow_rays_per_pixel": st["shadow_rays_per_pixel"],
                     "gather_points_per_pixel": st["gather_points_per_pixel"],
                     "gather_split_share": st["gather_split_share"]})
    return rows


def comparison(tools, runner, cfg, key, scene):
    res, vpls, spp = cfg["res"], cfg["vpls"], cfg["compare_spp"]
    crop = tools.crop_window(res, SCENES[key]["crop_center"], cfg["accuracy_crop"])
    ref = runner.render(f"{key}_vpl_crop", scene, lb.vpl_spec(vpls) + ' "string gatherscope" "pixel"', res,
                        spp=spp, crop=crop)
    ref_rgb = tools.read_rgb(ref["exr"])
    out = {"crop": crop, "vpl_seconds": ref["stats"]["render_seconds"]}
    for name, spec in (("mdlc", mdlc_spec(vpls)), ("lightcuts", lightcuts_spec(vpls))):
        run = runner.render(f"{key}_{name}_crop", scene, spec, res, spp=spp, crop=crop)
        img = tools.read_channels(run["exr"], ["R", "G", "B"])
        bound = tools.read_channels(run["exr"], [f"{name}.errorbound"])[..., 0] if name == "mdlc" else None
        st, _ = tools.accuracy(img, ref_rgb, errorbound=bound)
        out[name] = {"accuracy": st, "crop_seconds": run["stats"]["render_seconds"]}
    # Speed on a larger crop (vpl is not needed there): the shading time per method at the same spp.
    speed_crop = tools.crop_window(res, SCENES[key]["crop_center"], cfg["speed_crop"])
    for name, spec in (("mdlc", mdlc_spec(vpls)), ("lightcuts", lightcuts_spec(vpls))):
        run = runner.render(f"{key}_{name}_speed", scene, spec, res, spp=spp, crop=speed_crop)
        out[name]["speed_seconds"] = run["stats"]["render_seconds"]
        out[name]["speed_stats"] = {k: run["stats"].get(k) for k in ("mean_pairs_per_pixel", "mean_cut_size",
                                                                     "shadow_rays", "pixels_rendered")}
    out["speed_crop"] = speed_crop
    out["speedup"] = out["lightcuts"]["speed_seconds"] / max(out["mdlc"]["speed_seconds"], 1e-9)
    return out


def plot(results, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for key, r in results["scenes"].items():
        spp = [row["spp"] for row in r["scaling"]]
        axes[0].plot(spp, [row["render_seconds"] / r["scaling"][0]["render_seconds"] for row in r["scaling"]],
                     marker="o", label=SCENES[key]["label"])
        axes[1].plot(spp, [row["pairs"] for row in r["scaling"]], marker="o", label=SCENES[key]["label"])
    for ax, title in zip(axes, ("render time / time at 1 spp", "pairs per pixel")):
        ax.set_xscale("log", base=2)
        ax.set_xlabel("gather points per pixel (spp)")
        ax.set_title(title)
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def report(results, docs):
    cfg = results["config"]
    pct = lambda v: f"{100 * v:.2f}%"
    lines = ["# mdlc benchmark", "",
             f"Written by `{results['command']}` on {results['started']} ({results['machine']['cpu']}, "
             f"{results['machine']['cores']} cores), commit {results['git']['commit']}"
             + (" with modified files" if results["git"]["modified_tracked_files"] else "") + ".",
             f"{cfg['res']}x{cfg['res']}, {cfg['vpls']} VPLs, mdlc and lightcuts at their defaults.", "",
             "## Cost against gather points per pixel (whole image)", "",
             "| scene | spp | render time | vs 1 spp | pairs / pixel | shadow rays / pixel | gather split share |",
             "|---|---|---|---|---|---|---|"]
    for key, r in results["scenes"].items():
        t1 = r["scaling"][0]["render_seconds"]
        for row in r["scaling"]:
            lines.append(f"| {key} | {row['spp']} | {row['render_seconds']:.2f} s | "
                         f"{row['render_seconds'] / t1:.2f}x | {row['pairs']:.0f} | "
                         f"{row['shadow_rays_per_pixel']:.0f} | {row['gather_split_share']:.2f} |")
    lines += ["", "![scaling](mdlc_scaling.png)", "",
              f"## Against vpl and per-sample lightcuts at {cfg['compare_spp']} spp", "",
              f"Accuracy on a {cfg['accuracy_crop']}x{cfg['accuracy_crop']} crop against vpl with gatherscope pixel "
              f"(the same gather points and VPLs); speed on a {cfg['speed_crop']}x{cfg['speed_crop']} crop.", "",
              "| scene | method | within 2% | p99 error | HDR-FLIP | outside error bound | speed-crop time | "
              "speed-up |", "|---|---|---|---|---|---|---|---|"]
    for key, r in results["scenes"].items():
        c = r["comparison"]
        for name in ("mdlc", "lightcuts"):
            a = c[name]["accuracy"]
            outside = pct(a["share_error_above_bound"]) if "share_error_above_bound" in a else "-"
            speedup = f"{c['speedup']:.1f}x" if name == "mdlc" else "1x"
            lines.append(f"| {key} | {name} | {pct(a['share_within_2pct'])} | {pct(a['rel_error_p99'])} | "
                         f"{a['flip_hdr_mean']:.4f} | {outside} | {c[name]['speed_seconds']:.2f} s | {speedup} |")
    measured = {k: r["measured"] for k, r in results["scenes"].items() if "measured" in r}
    if measured:
        lines += ["", "Merged report (`--merge`): each scene was measured at", ""]
        lines += [f"- {k}: commit {m['commit'][:10]}, `{m['command']}`" for k, m in measured.items()]
    lines.append("")
    (docs / "mdlc.md").write_text("\n".join(lines))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="small resolutions and counts: a smoke test")
    ap.add_argument("--res", type=int, help="film resolution (default: the mode's)")
    ap.add_argument("--vpls", type=int, help="VPL count (default: the mode's)")
    ap.add_argument("--scenes", default=",".join(SCENES), help="comma-separated: " + ", ".join(SCENES))
    ap.add_argument("--merge", action="store_true",
                    help="keep the other scenes of the existing mdlc.json (same resolution and VPLs) in the report")
    lb.add_runner_args(ap)
    args = ap.parse_args()
    tools, cfg, docs, runner = lb.open_mode_bench(args, __file__, MODES, "mdlc")
    mode = "quick" if args.quick else "full"
    started = time.time()
    results = lb.start_results("mdlc_bench.py", mode=mode, config=cfg)
    try:
        for key in args.scenes.split(","):
            scene = REPO_ROOT / SCENES[key]["file"]
            results["scenes"][key] = {"scaling": scaling(runner, cfg, key, scene),
                                      "comparison": comparison(tools, runner, cfg, key, scene)}
    except (tools.BenchError, KeyError) as e:
        print(f"[mdlc_bench] {e}", file=sys.stderr)
        return 2
    results["bench_seconds"] = time.time() - started
    error = lb.merge_previous_scenes(results, docs / "mdlc.json") if args.merge else None
    if error:
        print(f"[mdlc_bench] {error}", file=sys.stderr)
        return 2
    (docs / "mdlc.json").write_text(json.dumps(results, indent=1))
    plot(results, docs / "mdlc_scaling.png")
    report(results, docs)
    print(f"[mdlc_bench] wrote {docs / 'mdlc.md'} in {results['bench_seconds']:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
