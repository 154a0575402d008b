"""Plots and the Markdown report of bench/lightcuts_bench.py (reads only the results dictionary and images)."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402,F401
import numpy as np  # noqa: E402

from lightcuts_tools import srgb_u8  # noqa: E402

# The targets.
TARGET_SPEEDUP = 100.0
TARGET_WITHIN = 0.99
TARGET_CUT = 400.0
TARGET_SCALING = 3.0
TARGET_BYTES = 64.0
TARGET_BUILD_S = 2.0


def write_all(res, figs, docs):
    plot_time_vs_error(res, docs / "lc_time_vs_error.png")
    if res.get("scaling"):
        plot_scaling(res, docs / "lc_scaling.png")
    if figs:
        plot_crops(res, figs, docs / "lc_crops.png")
        plot_images(res, figs, docs / "lc_images.png")
        plot_bias(res, figs, docs / "lc_bias.png")
    (docs / "lightcuts.md").write_text(markdown(res))


# ---------------------------------------------------------------------------------------------------------------
# Plots


def plot_time_vs_error(res, path):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for (key, sc), color in zip(res["scenes"].items(), ("tab:blue", "tab:red", "tab:olive")):
        rows = sc["crop"]["sweep"]
        t = [r["render_seconds"] for r in rows]
        for ax, metric in zip(axes, ("rel_error_mean", "rel_error_p99")):
            e = [r["accuracy"][metric] for r in rows]
            ax.plot(e, t, "o-", color=color, label=f"{sc['label']}: lightcuts")
            for r, x, y in zip(rows, e, t):
                ax.annotate(f"{r['maxerror']:g}", (x, y), textcoords="offset points", xytext=(4, 4), fontsize=8)
            ax.axhline(sc["crop"]["vpl"]["render_seconds"], color=color, ls="--", lw=1,
                       label=f"{sc['label']}: vpl (brute force)")
    px = res["scenes"]["cornell"]["crop"]["crop_pixels"]
    for ax, name in zip(axes, ("mean", "99th percentile")):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.xaxis.set_major_formatter(matplotlib.ticker.PercentFormatter(1.0, decimals=1))
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_xlabel(f"{name} of per-pixel relative luminance error vs vpl")
        ax.set_ylabel("render time [s]")
        ax.grid(True, which="both", alpha=0.3)
    axes[1].axvline(0.02, color="gray", ls=":", lw=1)
    axes[0].legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, 0.88))
    fig.suptitle(f"Lightcuts time vs error, maxerror labelled; {px[1] - px[0]}x{px[3] - px[2]} crop of "
                 f"{res['config']['res']}x{res['config']['res']}, {res['config']['vpls']} VPLs, 1 spp", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_scaling(res, path):
    rows = res["scaling"]["rows"]
    n = [r["vpl_count"] for r in rows]
    fig, axes = plt.subplots(2, 2, figsize=(10, 7.5))
    ax = axes[0, 0]
    ax.plot(n, [r["render_seconds"] for r in rows], "o-", label="lightcuts render_seconds")
    ax.plot(n, [r["shading_seconds"] for r in rows], "s--", label="lightcuts without VPL gen. + tree build")
    vr = [r for r in rows if "vpl" in r]
    if vr:
        ax.plot([r["vpl_count"] for r in vr], [r["vpl"]["render_seconds"] for r in vr], "^-", label="vpl")
    ax.set_ylabel("render time [s]")
    ax.set_yscale("log")
    ax.legend(fontsize=8)
    axes[0, 1].plot(n, [r["mean_cut_size"] for r in rows], "o-")
    axes[0, 1].axhline(TARGET_CUT, color="gray", ls=":", label=f"target {TARGET_CUT:g}")
    axes[0, 1].set_ylabel("mean cut size")
    axes[0, 1].legend(fontsize=8)
    axes[1, 0].plot(n, [r["tree_build_seconds"] for r in rows], "o-")
    axes[1, 0].axhline(TARGET_BUILD_S, color="gray", ls=":", label=f"target {TARGET_BUILD_S:g} s at 1e6")
    axes[1, 0].set_ylabel("tree build [s]")
    axes[1, 0].set_yscale("log")
    axes[1, 0].legend(fontsize=8)
    axes[1, 1].plot(n, [r["tree_bytes_per_light"] for r in rows], "o-")
    axes[1, 1].axhline(TARGET_BYTES, color="gray", ls=":", label=f"target <= {TARGET_BYTES:g}")
    axes[1, 1].set_ylabel("tree memory [bytes / light]")
    axes[1, 1].set_ylim(0, 1.5 * max(TARGET_BYTES, max(r["tree_bytes_per_light"] for r in rows)))
    axes[1, 1].legend(fontsize=8)
    for a in axes.ravel():
        a.set_xscale("log")
        a.set_xlabel("VPLs")
        a.grid(True, which="both", alpha=0.3)
    s = res["scaling"]["res"]
    fig.suptitle(f"Lightcuts scaling, Cornell box {s}x{s}, 1 spp, maxerror {res['default_maxerror']}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_crops(res, figs, path):
    keys = list(res["scenes"])
    fig, axes = plt.subplots(len(keys), 4, figsize=(13, 3.4 * len(keys)), squeeze=False)
    for row, key in zip(axes, keys):
        f = figs[key]
        row[0].imshow(srgb_u8(f["vpl"]))
        row[0].set_title(f"{key}: vpl (reference)", fontsize=9)
        row[1].imshow(srgb_u8(f["lc"]))
        row[1].set_title(f"lightcuts, maxerror {res['default_maxerror']}", fontsize=9)
        im = row[2].imshow(100 * f["rel"], cmap="viridis", vmin=0, vmax=5)
        row[2].set_title("|relative luminance error| [%]", fontsize=9)
        fig.colorbar(im, ax=row[2], fraction=0.046)
        im = row[3].imshow(f["flip"], cmap="magma", vmin=0, vmax=1)
        row[3].set_title("HDR-FLIP", fontsize=9)
        fig.colorbar(im, ax=row[3], fraction=0.046)
        for a in row:
            a.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def plot_images(res, figs, path):
    keys = list(res["scenes"])
    fig, axes = plt.subplots(len(keys), 2, figsize=(9, 4.4 * len(keys)), squeeze=False)
    for row, key in zip(axes, keys):
        f, sc = figs[key], res["scenes"][key]
        x0, x1, y0, y1 = sc["crop"]["crop_pixels"]
        row[0].imshow(srgb_u8(f["full"]))
        row[0].add_patch(plt.Rectangle((x0 - 0.5, y0 - 0.5), x1 - x0, y1 - y0, fill=False, ec="cyan", lw=1))
        row[0].set_title(f"{sc['label']}: lightcuts ({sc['full']['render_seconds']:.1f} s); crop in cyan",
                         fontsize=9)
        im = row[1].imshow(f["full_cutsize"], cmap="viridis")
        row[1].set_title(f"cut size (mean {sc['full']['mean_cut_size']:.0f})", fontsize=9)
        fig.colorbar(im, ax=row[1], fraction=0.046)
        for a in row:
            a.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def plot_bias(res, figs, path):
    keys = list(res["scenes"])
    fig, axes = plt.subplots(len(keys), 3, figsize=(11, 3.6 * len(keys)), squeeze=False)
    for row, key in zip(axes, keys):
        b, sc = figs[key]["bias"], res["scenes"][key]["bias"]
        row[0].imshow(srgb_u8(b["path"]))
        row[0].set_title(f"{key}: path, {sc['path_spp']} spp", fontsize=9)
        row[1].imshow(srgb_u8(b["vpl"]))
        row[1].set_title(f"vpl, {res['config']['vpls']} VPLs", fontsize=9)
        im = row[2].imshow(100 * b["block_rel"], cmap="coolwarm", vmin=-20, vmax=20)
        row[2].set_title(f"(vpl - path) / path per {sc['vpl_vs_path']['block']}x{sc['vpl_vs_path']['block']} "
                         "block [%]", fontsize=9)
        fig.colorbar(im, ax=row[2], fraction=0.046)
        for a in row:
            a.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


# ---------------------------------------------------------------------------------------------------------------
# Markdown


def pct(x, digits=2):
    return "n/a" if x is None else f"{100 * x:.{digits}f} %"


def spct(x, digits=2):
    return "n/a" if x is None else f"{100 * x:+.{digits}f} %"


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out) + "\n"


def yes(ok):
    return "**met**" if ok else "**missed**"


def default_row(sc, res):
    return sc["crop"]["builders"][res.get("default_builder", "topdown")]


def seed_spread(sc):
    """min / mean / max share of pixels within 2 % over the representative seeds, or None."""
    rows = sc["crop"].get("treeseeds") or []
    if len(rows) < 2:
        return None
    w = [r["accuracy"]["share_within_2pct"] for r in rows]
    return min(w), float(np.mean(w)), max(w), len(w)


def targets(res):
    rows = []
    for key, sc in res["scenes"].items():
        d = default_row(sc, res)
        ok = (max(d["speedup_render"], d["speedup_cpu"]) >= TARGET_SPEEDUP
              and d["accuracy"]["share_within_2pct"] >= TARGET_WITHIN)
        meeting = [r for r in sc["crop"]["sweep"] if r["accuracy"]["share_within_2pct"] >= TARGET_WITHIN]
        alt = ("; no maxerror tried keeps 99 % within 2 %" if not meeting else
               "; fastest maxerror that keeps 99 % within 2 %: " +
               ", ".join(f"{r['maxerror']:g} ({r['speedup_render']:.1f}x)"
                         for r in sorted(meeting, key=lambda r: -r["speedup_render"])[:1]))
        sr, sc_ = d["speedup_render"], d["speedup_cpu"]
        if max(sr, sc_) > 1.25 * min(sr, sc_):
            alt += ("; the wall-clock and CPU-time speed-ups differ because the two renders got different shares "
                    "of the shared cores (see the load averages in the JSON); the CPU-time ratio is the steadier")
        spread = seed_spread(sc)
        if spread:
            alt += (f"; with the paper's random representatives, over {spread[3]} draws (treeseed) "
                    f"{pct(spread[0], 1)} to {pct(spread[2], 1)} within 2 % (mean {pct(spread[1], 1)})")
        rows.append((f"lightcuts >= {TARGET_SPEEDUP:g}x faster than vpl with >= 99 % of pixels within 2 % "
                     f"({key}, maxerror {res['default_maxerror']})",
                     f"{d['speedup_render']:.1f}x faster (CPU time: {d['speedup_cpu']:.1f}x), "
                     f"{pct(d['accuracy']['share_within_2pct'], 1)} within 2 %"
                     + alt, yes(ok)))
    for key, sc in res["scenes"].items():
        c = sc["full"]["mean_cut_size"]
        rows.append((f"mean cut <= {TARGET_CUT:g} ({key}, {sc['full']['res']}x{sc['full']['res']}, "
                     f"{sc['full']['vpl_count']} VPLs)", f"{c:.1f}", yes(c <= TARGET_CUT)))
    by_n = {r["vpl_count"]: r for r in res["scaling"]["rows"]}
    n4, n6 = _closest(by_n, 10000), _closest(by_n, 1000000)
    if n4 and n6 and n6 >= 900000:
        ratio = by_n[n6]["render_seconds"] / by_n[n4]["render_seconds"]
        rs = by_n[n6]["shading_seconds"] / by_n[n4]["shading_seconds"]
        rc = by_n[n6]["cpu_seconds"] / by_n[n4]["cpu_seconds"]
        ok_r, ok_c = ratio <= TARGET_SCALING, rc <= TARGET_SCALING
        verdict = yes(ok_r) if ok_r == ok_c else (f"**mixed**: {'met' if ok_r else 'missed'} by render time, "
                                                  f"{'met' if ok_c else 'missed'} by CPU time")
        rows.append(("1e4 -> 1e6 lights costs <= 3x the time (Cornell box)",
                     f"{ratio:.2f}x (render_seconds {by_n[n4]['render_seconds']:.2f} -> "
                     f"{by_n[n6]['render_seconds']:.2f} s; CPU time {rc:.2f}x; without VPL generation and tree "
                     f"build {rs:.2f}x)", verdict))
        b = by_n[n6]["tree_build_seconds"]
        rows.append((f"1e6-light tree built in <= 2 s (default builder, {res.get('default_builder', 'topdown')})",
                     f"{b:.2f} s", yes(b <= TARGET_BUILD_S)))
    else:
        rows.append(("1e4 -> 1e6 lights costs <= 3x the time", "not measured (1e6 not run in this mode)", "n/a"))
        rows.append(("1e6-light tree built in <= 2 s", "not measured in this mode", "n/a"))
    worst = max(r["tree_bytes_per_light"] for r in res["scaling"]["rows"])
    rows.append((f"tree memory <= {TARGET_BYTES:g} bytes per light", f"{worst:.2f} (largest over the scaling runs)",
                 yes(worst <= TARGET_BYTES)))
    return table(["target", "measured", "verdict"], rows)


def _closest(by_n, n):
    return min(by_n, key=lambda k: abs(k - n)) if by_n else None


def load_summary(res):
    loads = [x for pair in res["run_loads"] for x in pair]
    return (f"1-minute load average {min(loads):.2f} to {max(loads):.2f} (mean {np.mean(loads):.2f}) over the "
            f"renders; {res['load_start'][0]:.2f} at the start, {res['load_end'][0]:.2f} at the end")


def section_setup(res):
    m, g = res["machine"], res["git"]
    reused = res.get("reused_renders", 0)
    when = (f"Run {res['started']} with `{res['command']}` ({res['mode']} mode): {res['bench_seconds'] / 60:.1f} "
            f"minutes in all")
    if reused:
        when += (f" for this invocation, which reused {reused} of its {res['renders']} renders from an earlier one "
                 f"(`--reuse`, same command line and binary); the {res['renders']} renders took "
                 f"{res['render_wall_total_seconds'] / 60:.1f} minutes of wall time in sum")
    return (when + ".\n\n"
            f"- Machine: {m['cpu']}, **{m['cores']} cores, possibly shared with other processes**; "
            f"{load_summary(res)} (a load above 0 before a render means other work ran). Times are wall-clock "
            "and were measured under that load; the CPU-time ratios (user + system of the lcrender process) are less sensitive to it.\n"
            f"- lcrender: `{res['lcrender']}` built {res['lcrender_mtime']}, git {g['commit']} "
            f"({g['modified_tracked_files']} tracked files modified in the work tree), `--nthreads "
            f"{res['nthreads']}`, `--spp 1` for VPL methods.\n"
            f"- Lightcuts timings on the crops and in the scaling runs are the fastest of "
            f"{res['config'].get('timing_repeats', 1)} runs (all runs are in the JSON); vpl, path and the "
            "whole-image lightcuts renders ran once.\n"
            "- VPL parameters everywhere: `maxdepth 5`, `mindist 0.01`, `vplseed 0`; lightcuts: `maxcutsize "
            f"1000`, `minerror 1e-4`, `treebuilder {res.get('default_builder', 'topdown')}` unless stated.\n")


def section_accuracy(res):
    rows = []
    for key, sc in res["scenes"].items():
        c, d = sc["crop"], default_row(sc, res)
        a, v = d["accuracy"], c["vpl"]
        x0, x1, y0, y1 = c["crop_pixels"]
        rows += [
            (key, "crop (pixels x0-x1, y0-y1) / --cropwindow",
             f"{x0}-{x1}, {y0}-{y1} ({a['pixels']} px) / " + " ".join(f"{f:g}" for f in c["crop_fractions"])),
            (key, "vpl render / CPU [s]", f"{v['render_seconds']:.2f} / {v['cpu_seconds']:.2f}"),
            (key, "lightcuts render / CPU [s]", f"{d['render_seconds']:.3f} / {d['cpu_seconds']:.2f}"),
            (key, "speed-up: render time / CPU time / shading only",
             f"{d['speedup_render']:.1f}x / {d['speedup_cpu']:.1f}x / {d['speedup_shading']:.1f}x"),
            (key, "shadow rays per shading point: vpl / lightcuts",
             f"{v['shadow_rays_per_shading_point']:.0f} / {d['shadow_rays_per_shading_point']:.1f}"),
            (key, "mean cut size (crop)", f"{d['mean_cut_size']:.1f}"),
            (key, "eps (1e-3 x mean reference luminance)", f"{a['eps']:.3g}"),
            (key, "relative error: mean / median / 99th pct / max",
             f"{pct(a['rel_error_mean'])} / {pct(a['rel_error_median'])} / {pct(a['rel_error_p99'])} / "
             f"{pct(a['rel_error_max'])}"),
            (key, "pixels within 2 % / over 2 %",
             f"{pct(a['share_within_2pct'], 1)} / {pct(a['share_over_2pct'], 1)}"),
            (key, "signed mean relative error; crop mean luminance difference",
             f"{spct(a['signed_rel_error_mean'])}; {spct(a['mean_luminance_rel_diff'])}"),
            (key, "HDR-FLIP mean / LDR-FLIP mean", f"{a['flip_hdr_mean']:.4f} / {a['flip_ldr_mean']:.4f}"),
            (key, "pixels whose error exceeds the errorbound AOV", pct(a.get("share_error_above_bound"))),
            (key, "pixels whose cut stopped at maxcutsize; share of the over-2 % pixels among them",
             f"{pct(a.get('share_at_maxcutsize'), 1)}; {pct(a.get('share_of_over_2pct_at_maxcutsize'), 1)}"),
        ]
    full = []
    for key, sc in res["scenes"].items():
        f = sc["full"]
        full.append((key, f"{f['res']}x{f['res']}", f["vpl_count"], f"{f['render_seconds']:.2f}",
                     f"{f['cpu_seconds']:.1f}", f"{f['mean_cut_size']:.1f}",
                     f"{f['shadow_rays_per_shading_point']:.1f}", f"{f['nodes_visited_per_shading_point']:.0f}",
                     f"{f['vpl_generation_seconds']:.3f}", f"{f['tree_build_seconds']:.3f}",
                     pct(f.get("share_at_maxcutsize"), 1), " ".join(str(h) for h in f.get("cut_size_histogram_pow2", []))))
    return ("## 1. Lightcuts against vpl on the same VPLs and pixels\n\n"
            f"Both integrators render the same crop of the {res['config']['res']}x{res['config']['res']} film with "
            f"{res['config']['vpls']} VPLs (same `vplseed`), so they see the same VPLs and the same camera rays; "
            f"lightcuts uses maxerror {res['default_maxerror']}. The per-pixel error is "
            "|L_lc - L_vpl| / max(L_vpl, eps) of Rec. 709 luminance, eps = 1e-3 x the crop's mean vpl luminance. "
            "FLIP (flip-evaluator 1.7, default 67 pixels per degree) is given as HDR-FLIP on the linear images and "
            "LDR-FLIP on their sRGB encodings (exposure 1, clamped). Speed-up = vpl time / lightcuts time on the "
            "same pixels: `render_seconds` (includes VPL generation, tree build and the 16x16 minerror pre-pass), "
            "CPU seconds of the process, and shading only (render_seconds minus VPL generation and tree build).\n\n"
            + table(["scene", "quantity", "value"], rows)
            + "\nThe errorbound check allows 1e-3 relative slack for the half-float EXR values.\n\n"
            "![crops](lc_crops.png)\n\n" + section_treeseeds(res) + "### Whole image, lightcuts only\n\n"
            + table(["scene", "resolution", "VPLs", "render [s]", "CPU [s]", "mean cut", "shadow rays / point",
                     "nodes visited / point", "VPL gen. [s]", "tree build [s]", "pixels at maxcutsize",
                     "cut-size histogram, pow2 bins [1,2) [2,4) ..."], full)
            + "\n![images](lc_images.png)\n")


def section_treeseeds(res):
    rows = []
    for key, sc in res["scenes"].items():
        draws = [("central (default)", default_row(sc, res))]
        draws += [(f"random, treeseed {r['treeseed']}", r) for r in sc["crop"].get("treeseeds") or []]
        for label, r in draws:
            a = r["accuracy"]
            rows.append((key, label, pct(a["share_within_2pct"], 1), pct(a["rel_error_mean"]),
                         pct(a["rel_error_p99"]), spct(a["mean_luminance_rel_diff"])))
    if len(rows) <= len(res["scenes"]):
        return ""
    return ("### The same VPLs and tree, other representatives\n\n"
            "By default each inner node keeps the child representative nearer the cluster's luminance-weighted "
            "mean (`representative central`). The paper draws it in proportion to intensity instead "
            "(`representative random`, seed `treeseed`, default the `vplseed`): unbiased over tree builds, but a "
            "crop's pixels share the large clusters of their cuts, so their errors are correlated and the share "
            "of pixels within 2 % depends on the draw much more than on the pixels. Same crops, maxerror "
            + f"{res['default_maxerror']}" + ", default builder:\n\n"
            + table(["scene", "representatives", "within 2 %", "mean rel. err", "99th pct",
                     "crop mean luminance diff"], rows) + "\n")


def section_bias(res):
    rows = []
    for key, sc in res["scenes"].items():
        b = sc["bias"]
        for label, s in (("vpl", b["vpl_vs_path"]), ("lightcuts", b["lc_vs_path"])):
            run = b["vpl_run"] if label == "vpl" else b["lc_run"]
            rows.append((key, label, f"{run['render_seconds']:.1f}",
                         " ".join(f"{x:.4f}" for x in s["mean_rgb_path"]),
                         " ".join(f"{x:.4f}" for x in s["mean_rgb_test"]),
                         " ".join(spct(x, 1) for x in s["rel_diff_rgb"]),
                         f"{spct(s['rel_diff_luminance'])} +- {pct(s['path_mean_rel_noise_sd'])}",
                         f"{pct(s['block_rel_diff_mean_abs'], 1)} (noise {pct(s['block_rel_noise_mean_abs'], 1)})",
                         f"{spct(s['block_rel_diff_p10'], 1)} / {spct(s['block_rel_diff_p90'], 1)}",
                         s["mask_pixels"]))
    b0 = next(iter(res["scenes"].values()))["bias"]
    pt = ", ".join(f"{k} {sum(r['render_seconds'] for r in sc['bias']['path_runs']):.1f} s"
                   for k, sc in res["scenes"].items())
    return ("## 2. Bias of the VPL image against path tracing\n\n"
            f"Whole image at {b0['res']}x{b0['res']}: `{b0['path_spec']}` with {b0['path_spp']} spp (two renders "
            f"of {b0['path_spp'] // 2} spp, seeds 1 and 2, averaged; path time {pt}) against `vpl` and `lightcuts` "
            f"with {res['config']['vpls']} VPLs at 1 spp. Pixels of the directly visible light (a channel above 2, "
            "grown by 2 pixels) are left out. +- is one standard deviation of the path image's mean from its "
            "noise (spread of 8x8-block means of seed 1 - seed 2). The block columns compare 8x8-block mean "
            "luminances (negative: the VPL image is darker there); section 2b splits the difference by path "
            "depth.\n\n"
            + table(["scene", "image", "time [s]", "path mean RGB", "image mean RGB", "rel. diff RGB",
                     "rel. diff luminance", "mean abs block diff", "block diff 10th / 90th pct",
                     "masked px"], rows)
            + "\n![bias](lc_bias.png)\n" + section_bias_by_depth(res))


def section_bias_by_depth(res):
    rows, d0 = [], None
    for key, sc in res["scenes"].items():
        d0 = sc["bias_by_depth"]
        prev_p = prev_v = 0.0
        for r in d0["rows"]:
            yp, yv = r["mean_luminance_path"], r["mean_luminance_test"]
            added = (yv - prev_v) / (yp - prev_p) if yp != prev_p else None
            rows.append((key, r["maxdepth"], f"{yp:.5f}", f"{yv:.5f}",
                         f"{spct(r['rel_diff_luminance'])} +- {pct(r['path_mean_rel_noise_sd'])}",
                         f"{added:.3f}" if added is not None else "n/a"))
            prev_p, prev_v = yp, yv
    if d0 is None:
        return ""
    return ("\n### 2b. By path depth\n\n"
            f"`vpl` with `maxdepth` d against `path` with the same `maxdepth` d, whole image at "
            f"{d0['res']}x{d0['res']}, {d0['vpls']} VPLs, path {d0['path_spp']} spp (two seeds), light pixels "
            "left out as above. The last column is the mean luminance that depth d adds in the VPL image divided "
            "by what it adds in the path-traced one (1 = that bounce is right).\n\n"
            + table(["scene", "maxdepth", "path mean lum.", "vpl mean lum.", "rel. diff", "VPL / path gain of "
                     "this depth"], rows))


def section_sweep(res):
    rows = []
    for key, sc in res["scenes"].items():
        for r in sc["crop"]["sweep"]:
            a = r["accuracy"]
            rows.append((key, f"{r['maxerror']:g}", f"{r['render_seconds']:.3f}", f"{r['speedup_render']:.1f}x",
                         f"{r['speedup_cpu']:.1f}x", f"{r['mean_cut_size']:.1f}",
                         f"{r['shadow_rays_per_shading_point']:.1f}", pct(a["rel_error_mean"]),
                         pct(a["rel_error_p99"]), pct(a["share_over_2pct"], 1), spct(a["signed_rel_error_mean"]),
                         f"{a['flip_hdr_mean']:.4f}", pct(a.get("share_error_above_bound")),
                         pct(a.get("share_at_maxcutsize"), 1)))
        v = sc["crop"]["vpl"]
        rows.append((key, "vpl", f"{v['render_seconds']:.2f}", "1x", "1x", f"{v['vpl_count']}",
                     f"{v['shadow_rays_per_shading_point']:.0f}", "0", "0", "0", "0", "0", "", ""))
    return ("## 3. Time against error\n\n"
            "Same crops, VPLs and reference as in section 1.\n\n"
            + table(["scene", "maxerror", "render [s]", "speed-up (render)", "speed-up (CPU)", "mean cut",
                     "shadow rays / point", "mean rel. err", "99th pct", "over 2 %", "signed mean", "HDR-FLIP",
                     "error > bound", "cut at maxcutsize"], rows)
            + "\n![time vs error](lc_time_vs_error.png)\n")


def section_scaling(res):
    s = res["scaling"]
    rows = []
    for r in s["rows"]:
        v = r.get("vpl")
        rows.append((r["vpl_count"], f"{r['render_seconds']:.2f}", f"{r['shading_seconds']:.2f}",
                     f"{r['cpu_seconds']:.1f}", f"{r['mean_cut_size']:.1f}",
                     f"{r['shadow_rays_per_shading_point']:.1f}", f"{r['vpl_generation_seconds']:.3f}",
                     f"{r['tree_build_seconds']:.3f}", f"{r['tree_memory_bytes'] / 2**20:.2f}",
                     f"{r['tree_bytes_per_light']:.2f}",
                     ", ".join(f"{x['render_seconds']:.2f}" for x in r.get("repeats", [])),
                     f"{v['render_seconds']:.1f}" if v else "not run",
                     f"{r['speedup_render']:.1f}x" if v else "",
                     pct(r["accuracy"]["share_within_2pct"], 1) if v else "",
                     pct(r["accuracy"]["rel_error_mean"]) if v else ""))
    by_n = {r["vpl_count"]: r for r in s["rows"]}
    ratios = []
    ns = sorted(by_n)
    for a, b in zip(ns, ns[1:]):
        ratios.append(f"{a} -> {b}: {by_n[b]['render_seconds'] / by_n[a]['render_seconds']:.2f}x")
    n4, n6 = _closest(by_n, 10000), _closest(by_n, 1000000)
    if n4 and n6 and n6 >= 900000:
        ratios.append(f"**1e4 -> 1e6: {by_n[n6]['render_seconds'] / by_n[n4]['render_seconds']:.2f}x** "
                      f"(shading only {by_n[n6]['shading_seconds'] / by_n[n4]['shading_seconds']:.2f}x, "
                      f"CPU time {by_n[n6]['cpu_seconds'] / by_n[n4]['cpu_seconds']:.2f}x)")
    return ("## 4. Scaling with the number of VPLs (Cornell box)\n\n"
            f"Whole image at {s['res']}x{s['res']}, 1 spp, maxerror {res['default_maxerror']}; vpl only at the "
            "small counts, where it finishes in reasonable time. The VPL column is `vpl_count`, the VPLs made for "
            "the budgets 1e3 ... 1e6.\n\n"
            + table(["VPLs", "lightcuts render [s]", "without VPL gen. + build [s]", "CPU [s]", "mean cut",
                     "shadow rays / point", "VPL gen. [s]", "tree build [s]", "tree MiB", "bytes / light",
                     "all runs [s]", "vpl render [s]", "speed-up", "within 2 %", "mean rel. err"], rows)
            + "\nTime ratios (render_seconds): " + "; ".join(ratios) + ".\n\n![scaling](lc_scaling.png)\n")


def section_builders(res):
    rows = []
    for key, sc in res["scenes"].items():
        for tb in ("topdown", "bottomup"):
            r = sc["crop"]["builders"][tb]
            a = r["accuracy"]
            rows.append((key, tb, f"{r['render_seconds']:.3f}", f"{r['speedup_render']:.1f}x",
                         f"{r['mean_cut_size']:.1f}", f"{r['shadow_rays_per_shading_point']:.1f}",
                         f"{r['tree_build_seconds']:.3f}", pct(a["rel_error_mean"]), pct(a["rel_error_p99"]),
                         pct(a["share_over_2pct"], 1), f"{a['flip_hdr_mean']:.4f}"))
    out = ("## 5. Tree builders\n\n"
           f"Same crops as section 1, {res['config']['vpls']} VPLs, maxerror {res['default_maxerror']}.\n\n"
           + table(["scene", "builder", "render [s]", "speed-up vs vpl", "mean cut", "shadow rays / point",
                    "tree build [s]", "mean rel. err", "99th pct", "over 2 %", "HDR-FLIP"], rows))
    ad = []
    for key, sc in res["scenes"].items():
        base = default_row(sc, res)
        for r in [dict(base, adaptiveshadow=0, shadow_rays_skipped=0)] + (sc["crop"].get("adaptiveshadow") or []):
            pts = max(1.0, r.get("shading_points", 1))
            ad.append((key, r["adaptiveshadow"], f"{r['render_seconds']:.3f}", f"{r['cpu_seconds']:.2f}",
                       f"{r['shadow_rays_per_shading_point']:.1f}", f"{r['shadow_rays_skipped'] / pts:.1f}",
                       pct(r["accuracy"]["rel_error_mean"]), pct(r["accuracy"]["share_within_2pct"], 1)))
    if len(ad) > len(res["scenes"]):
        out += ("\nWard-style adaptive shadow testing (`adaptiveshadow`; 0 = off, the default), same crops:\n\n"
                + table(["scene", "adaptiveshadow", "render [s]", "CPU [s]", "shadow rays / point",
                         "rays skipped / point", "mean rel. err", "within 2 %"], ad))
    if res.get("bottomup_build"):
        out += ("\nTree build time at large counts (Cornell box, 4x4-pixel crop; only the build matters):\n\n"
                + table(["builder", "VPLs", "tree build [s]", "VPL gen. [s]", "bytes / light"],
                        [(r["treebuilder"], r["vpl_count"], f"{r['tree_build_seconds']:.3f}",
                          f"{r['vpl_generation_seconds']:.3f}", f"{r['tree_bytes_per_light']:.2f}")
                         for r in res["bottomup_build"]]))
    return out


def observations(res):
    """Plain statements read off the numbers (no judgement beyond the targets)."""
    out = []
    for key, sc in res["scenes"].items():
        d = default_row(sc, res)
        a = d["accuracy"]
        v = sc["crop"]["vpl"]
        out.append(f"- {key}: on the crop lightcuts casts {d['shadow_rays_per_shading_point']:.0f} shadow rays per "
                   f"shading point against vpl's {v['shadow_rays_per_shading_point']:.0f} "
                   f"({v['shadow_rays_per_shading_point'] / d['shadow_rays_per_shading_point']:.0f}x fewer) but is "
                   f"only {d['speedup_render']:.1f}x faster: it visits "
                   f"{d['nodes_visited_per_shading_point']:.0f} tree nodes per point (bounds evaluated), at "
                   f"{1e6 * d['shading_seconds'] * d['threads'] / d['nodes_visited']:.2f} thread-us per node, "
                   f"against {1e6 * v['shading_seconds'] * v['threads'] / v['shadow_rays']:.2f} thread-us per VPL "
                   "(shadow ray + BSDF) in vpl (shading time x threads / count).")
        out.append(f"- {key}: at maxerror {res['default_maxerror']} the crop's luminance is "
                   f"{spct(a['mean_luminance_rel_diff'])} off vpl; the error is within the errorbound "
                   f"AOV in {pct(1 - a['share_error_above_bound'], 1)} of the pixels.")
        if a.get("share_at_maxcutsize"):
            out.append(f"- {key}: {pct(a['share_at_maxcutsize'], 1)} of the crop's pixels stopped at maxcutsize "
                       f"{res['config'].get('maxcutsize', 1000)}; they hold "
                       f"{pct(a['share_of_over_2pct_at_maxcutsize'], 1)} of the pixels over 2 % (mostly shadowed "
                       "floor: the error bounds take every cluster as visible, as in Walter et al. 2005, so a point "
                       "that sees few of its VPLs needs a very large cut); over the whole "
                       f"{sc['full']['res']}x{sc['full']['res']} image {pct(sc['full'].get('share_at_maxcutsize'), 1)}"
                       " of the pixels stop at maxcutsize.")
        bd = sc.get("bias_by_depth")
        if bd and len(bd["rows"]) >= 2:
            r1, r2 = bd["rows"][0], bd["rows"][1]
            gain = ((r2["mean_luminance_test"] - r1["mean_luminance_test"])
                    / (r2["mean_luminance_path"] - r1["mean_luminance_path"]))
            b = sc["bias"]["vpl_vs_path"]
            out.append(f"- {key}: vpl vs path at maxdepth 5: {spct(b['rel_diff_luminance'])} in mean luminance. "
                       f"Direct light alone (maxdepth 1) differs by {spct(r1['rel_diff_luminance'])}; the first "
                       f"indirect bounce (maxdepth 2 minus 1) carries {gain:.2f}x the path tracer's.")
    return "## Observations\n\n" + "\n".join(out) + "\n"


def markdown(res):
    out_dir = "bench/out/lightcuts-quick/" if res["mode"] == "quick" else "bench/out/lightcuts/"
    return ("# Lightcuts benchmark\n\n"
            "Written by `bench/lightcuts_bench.py` from its measurements (numbers in `lightcuts.json` beside this "
            f"file; images and per-render stats in `{out_dir}`, not kept in git). Scenes: `scenes/cornell-box/"
            "scene-v4.pbrt` (diffuse), `scenes/killeroos/killeroo-simple.pbrt` (coated diffuse) and "
            "`scenes/killeroos/killeroo-coated-gold.pbrt` (coated conductor, not among the issue's target "
            "scenes).\n\n"
            + section_setup(res) + "\n## Targets\n\n" + targets(res) + "\n" + observations(res) + "\n"
            + section_accuracy(res) + "\n"
            + section_bias(res) + "\n" + section_sweep(res) + "\n" + section_scaling(res) + "\n"
            + section_builders(res))
