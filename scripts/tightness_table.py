#!/usr/bin/env python3
"""Markdown tables of the bound-tightness figures (docs/bound-tests.md) from the TIGHTNESS lines the tests print:
    ./build/release/tests/bounds/test_bounds --gtest_filter='Tightness.*' | scripts/tightness_table.py
    ./build/release/tests/bounds/test_bounds_host | scripts/tightness_table.py --host
Each cell is median / 90th percentile of bound / true maximum (the maximum searched over the whole cluster)."""
import re
import sys

LINE = re.compile(r"^TIGHTNESS (\S+) n=(\d+) median (\S+) p90 (\S+)")


def fmt(x):
    v = float(x)
    if v != v or v == float("inf"):
        return "inf"
    return f"{v:.3g}" if v < 1e4 else f"{v:.1e}"


def main():
    host = "--host" in sys.argv
    rows = {}
    for line in sys.stdin:
        m = LINE.match(line)
        if m:
            rows[m.group(1)] = (int(m.group(2)), fmt(m.group(3)), fmt(m.group(4)))
    if host:
        print("| BxDF | cone: n | cone | box: n | box |")
        print("|---|---|---|---|---|")
        names = sorted({k.split("/")[1] for k in rows if k.startswith("host/")})
        for n in names:
            c, b = rows.get(f"host/{n}/cone"), rows.get(f"host/{n}/box")
            print(f"| {n} | {c[0]} | {c[1]} / {c[2]} | {b[0]} | {b[1]} / {b[2]} |")
        return
    metrics = ["G", "Gfast", "M", "Mlocal", "Mfast", "MG", "MGfast"]
    cases = []
    for k in rows:
        parts = k.split("/")
        if len(parts) == 4 and parts[0] != "host":
            case = tuple(parts[:3])
            if case not in cases:
                cases.append(case)
    lights = ["omni", "oriented", "directional"]
    families = ["diffuseR", "diffuseT", "ggxR", "ggxT", "sum", "coated"]
    order = {c: i for i, c in enumerate(cases)}  # a family's cases in the order its test runs them
    cases.sort(key=lambda c: (lights.index(c[0]) if c[0] in lights else 9,
                              families.index(c[1]) if c[1] in families else 9, order[c]))
    for degenerate in (False, True):
        suffix = "/degenerate" if degenerate else ""
        print(f"\n{'Degenerate' if degenerate else 'Regular'} configurations (n: ratios with a nonzero, finite truth, of M G; "
              "directional lights: of M)\n")
        print("| light | material | case | n | " + " | ".join(metrics) + " |")
        print("|---|---|---|---|" + "---|" * len(metrics))
        for case in cases:
            key = "/".join(case)
            cells = []
            for m in metrics:
                r = rows.get(key + "/" + m + suffix)
                cells.append(f"{r[1]} / {r[2]}" if r else "")
            n = rows.get(key + "/MG" + suffix) or rows.get(key + "/M" + suffix)
            print(f"| {' | '.join(case)} | {n[0] if n else ''} | " + " | ".join(cells) + " |")


main()
