#!/usr/bin/env python3
"""docs/peers.md from the JSON lines of benchmarks/peers/rebound_side_by_side.

Costs are medians over the rounds; errors are the same in every round (the
runs are deterministic). "At equal error" compares the cost each code needs
to reach a given final error, interpolated log-log along its curve (eps for
Bulirsch-Stoer, the step for Wisdom-Holman) between the two settings whose
errors bracket it; a code whose every setting errs more than the target has
no entry there.
"""
import json
import math
import statistics
import sys
from collections import defaultdict


def load(path):
    rows = [json.loads(line) for line in open(path) if line.startswith("{")]
    context = next(r for r in rows if r["section"] == "context")
    return context, [r for r in rows if r["section"] != "context"]


def medians(rows, key, cost_fields):
    """Rows grouped by key(row): the cost fields' medians, the rest as in the first row."""
    groups = defaultdict(list)
    for r in rows:
        groups[key(r)].append(r)
    out = {}
    for k, rs in groups.items():
        m = dict(rs[0])
        for f in cost_fields:
            m[f] = statistics.median(r[f] for r in rs)
        out[k] = m
    return out


def cost_at(points, target):
    """points: (error, cost). The cost at `target` error, log-log interpolated."""
    pts = sorted(points, key=lambda p: -p[0])
    best = None
    for (e1, c1), (e2, c2) in zip(pts, pts[1:]):
        if e1 >= target >= e2 and e1 > 0 and e2 > 0 and e1 != e2:
            w = (math.log(e1) - math.log(target)) / (math.log(e1) - math.log(e2))
            c = math.exp(math.log(c1) + w * (math.log(c2) - math.log(c1)))
            best = c if best is None else min(best, c)
    if pts and pts[0][0] <= target:  # every setting is better than the target: the cheapest bounds it
        c = min(p[1] for p in pts)
        best = c if best is None else min(best, c)
    return best


def fmt(x, digits=3):
    return "—" if x is None else f"{x:.{digits}g}"


def ratio(a, b):
    return "—" if a is None or b is None else f"{a / b:.1f}×"


def wh_speed_table(rows):
    m = medians(rows, lambda r: (r["n"], r["removal"]), ["rebound_ns", "keeler_ns"])
    out = ["| particles | removal | REBOUND WHFast | keeler | ratio |", "|---|---|---|---|---|"]
    for (n, removal), r in sorted(m.items(), key=lambda kv: (-kv[0][1], -kv[0][0])):
        out.append(f"| {int(n)} | {'Hill sphere, 1000 au' if removal else 'none'} | {fmt(r['rebound_ns'])} | "
                   f"{fmt(r['keeler_ns'])} | {ratio(r['rebound_ns'], r['keeler_ns'])} |")
    return out


def wh_error_tables(rows):
    m = medians(rows, lambda r: (r["steps"], r["corrector"]), ["rebound_us", "keeler_us"])
    out = ["| steps in 10^4 yr | corrector | REBOUND µs | REBOUND median / worst error | keeler µs | "
           "keeler median / worst error |", "|---|---|---|---|---|---|"]
    for (steps, order), r in sorted(m.items()):
        out.append(f"| {int(steps)} | {int(order) or 'none'} | {fmt(r['rebound_us'])} | "
                   f"{fmt(r['rebound_median'])} / {fmt(r['rebound_worst'])} | {fmt(r['keeler_us'])} | "
                   f"{fmt(r['keeler_median'])} / {fmt(r['keeler_worst'])} |")
    out += ["", "At equal error (the median particle's), each code with its cheapest corrector order there; "
            "µs per particle for the 10^4 yr:", "",
            "| median error | REBOUND WHFast | keeler | ratio | keeler without corrector |", "|---|---|---|---|---|"]
    for target in (1e-3, 1e-4, 1e-5, 1e-6):
        best = {}
        for code in ("rebound", "keeler"):
            costs = [cost_at([(r[f"{code}_median"], r[f"{code}_us"]) for (s, o), r in m.items() if o == order], target)
                     for order in sorted({o for _, o in m})]
            costs = [c for c in costs if c is not None]
            best[code] = min(costs) if costs else None
        plain = cost_at([(r["keeler_median"], r["keeler_us"]) for (s, o), r in m.items() if o == 0], target)
        out.append(f"| {target:g} | {fmt(best['rebound'])} | {fmt(best['keeler'])} | "
                   f"{ratio(best['rebound'], best['keeler'])} | {fmt(plain)} |")
    return out


def bs_tables(rows):
    m = medians(rows, lambda r: (r["n"], r["code"], r["eps"]), ["us_per_grain"])
    out = []
    for n in sorted({k[0] for k in m}):
        out += ["", f"**{int(n)} grains**, µs per grain for the 10^4 yr at equal final error "
                "(worst grain / median grain):", "",
                "| error | REBOUND BS | keeler, planet fixed | ratio | keeler, planet integrated | ratio |",
                "|---|---|---|---|---|---|"]
        for target in (1e-6, 1e-7, 1e-8, 1e-9, 1e-10):
            cells = []
            for which in ("worst", "median"):
                cost = {code: cost_at([(r[which], r["us_per_grain"]) for (nn, c, e), r in m.items()
                                       if nn == n and c == code], target)
                        for code in ("rebound", "keeler_fixed", "keeler_nbody")}
                cells.append(cost)
            w, md = cells
            row = [f"{target:g}"]
            row.append(f"{fmt(w['rebound'])} / {fmt(md['rebound'])}")
            for code in ("keeler_fixed", "keeler_nbody"):
                row.append(f"{fmt(w[code])} / {fmt(md[code])}")
                row.append(f"{ratio(w['rebound'], w[code])} / {ratio(md['rebound'], md[code])}")
            out.append("| " + " | ".join(row) + " |")
        out += ["", "Each setting (µs per grain; final error of the worst / median grain):", "",
                "| code | eps | µs per grain | worst / median error |", "|---|---|---|---|"]
        for (nn, code, eps), r in sorted(m.items(), key=lambda kv: (kv[0][1], -kv[0][2])):
            if nn == n:
                out.append(f"| {code} | {eps:g} | {fmt(r['us_per_grain'])} | {fmt(r['worst'])} / {fmt(r['median'])} |")
    return out


def main():
    context, rows = load(sys.argv[1])
    rounds = max(r["round"] for r in rows)
    sec = lambda s: [r for r in rows if r["section"] == s]
    print("# keeler and REBOUND side by side\n")
    print("Generated by `scripts/peers.sh` from "
          "[benchmarks/peers/rebound_side_by_side.cpp](../benchmarks/peers/rebound_side_by_side.cpp) "
          "(what each section runs, in its header) and `scripts/peer_tables.py`; do not edit by hand. "
          "To rerun it on your machine, get REBOUND's source (`git clone https://github.com/hannorein/rebound`, "
          "or any copy of its tree) and run `bash scripts/peers.sh <that folder>`: CMake compiles REBOUND "
          "from it (the option `KEELER_REBOUND_SOURCE`, off by default; REBOUND is never a dependency of "
          "keeler) and the script rewrites this page.\n")
    print(f"- CPU: {context['cpu']}, {int(context['cores'])} cores; keeler's loops ran as "
          f"{context['keeler_kernels']}; one thread for both codes.")
    print(f"- REBOUND {context['rebound_version']}, built from its source with -O3 and the same -march as keeler.")
    print(f"- {rounds} rounds, the two codes alternating run by run; costs are medians over the rounds.\n")
    print("## Wisdom–Holman: the benchmark's work\n")
    print("ns per particle-step; dt = 15000 d, 256-step calls, the benchmark system's particles:\n")
    print("\n".join(wh_speed_table(sec("wh_speed"))))
    print("\n## Wisdom–Holman with symplectic correctors: error against cost\n")
    print("1000 particles on regular orbits (a ≥ 130 au), 10^4 yr, no removal; final position errors "
          "|Δr|/r against Bulirsch–Stoer at eps = 10^-14 on the exact problem; µs per particle for the span. "
          "With a corrector both codes give the same errors to the digits shown: the corrected maps are the "
          "same map (kick–drift–kick conjugated to drift–kick–drift); without one, keeler's kick–drift–kick "
          "and WHFast's drift–kick–drift differ.\n")
    print("\n".join(wh_error_tables(sec("wh_error"))))
    print("\n## Bulirsch–Stoer: radiation pressure and Poynting–Robertson drag\n")
    print("β = 0.1, 10^4 yr; final position errors per grain against Bulirsch–Stoer at eps = 10^-14. REBOUND "
          "integrates its planet with the grains; keeler either reads it from its fixed orbit or takes "
          "`nbody_planets`, whose lone planet is the exact two-body orbit (more planets would be integrated and "
          "tabulated); either is made inside the timing. Among 1000 grains a few pass near the planet; their chaos "
          "sets the worst grain's error, and the reference's own error bounds what can be measured for them.")
    print("\n".join(bs_tables(sec("bs"))))


if __name__ == "__main__":
    main()
