#!/usr/bin/python3
"""Writes docs/benchmarks.md from Google Benchmark's JSON (scripts/bench.sh).

  bench_tables.py RUN.json                     the page, to standard output
  bench_tables.py --compare BEFORE.json AFTER.json
                                               a before/after table of the medians
  bench_tables.py --builds LABEL=RUN.json ...  one column per build (the first is the
                                               reference of the ratios), each build's
                                               context listed; the page
                                               scripts/bench_builds.sh writes

Every figure on the page comes from RUN.json: its context (CPU, compiler,
flags, the date) heads the page, the ratios are formed from medians of the
same run. Standard library only.
"""
import json
import sys

# The headline ratios: (what, numerator run, denominator run, counter).
RATIOS = [
    ("Kepler drift: batched over scalar, 10^4 particles",
     "BM_kepler_drift_scalar/10000", "BM_kepler_drift_batch/10000", "ns_per_particle"),
    ("Wisdom-Holman step: the plain scalar loop over keeler's map, 10^4 particles",
     "BM_wisdom_holman_scalar_reference/10000/iterations:20", "BM_wisdom_holman_step/10000/iterations:20",
     "ns_per_particle_step"),
    ("the same, 1000 particles",
     "BM_wisdom_holman_scalar_reference/1000/iterations:100", "BM_wisdom_holman_step/1000/iterations:100",
     "ns_per_particle_step"),
    ("Wisdom-Holman: two threads over one, 10^4 particles",
     "BM_wisdom_holman_step/10000/iterations:20", "BM_wisdom_holman_step_threads/10000/iterations:20/real_time",
     "ns_per_particle_step"),
    ("Bulirsch-Stoer: two threads over one",
     "BM_bulirsch_stoer_threads/1/real_time", "BM_bulirsch_stoer_threads/2/real_time", None),
]

# Counters shown in the tables, in this order, with their headings.
COUNTERS = [
    ("ns_per_particle", "ns / particle"),
    ("ns_per_particle_step", "ns / particle-step"),
    ("us_per_particle_orbit", "µs / particle-orbit"),
    ("ns_per_evaluation", "ns / evaluation"),
    ("ns_per_element", "ns / element"),
    ("ns_per_segment", "ns / segment"),
    ("build_ms", "build ms"),
    ("final_rel_error", "worst rel. error"),
    ("median_rel_error", "median rel. error"),
    ("rhs_per_orbit", "rhs / orbit"),
    ("lanes_busy", "lanes busy"),
    ("universal_share", "universal share"),
]

SECTIONS = [
    ("Kepler drift", ("BM_kepler_drift",)),
    ("Wisdom–Holman map", ("BM_wisdom_holman",)),
    ("Bulirsch–Stoer", ("BM_bulirsch_stoer",)),
    ("Bulirsch–Stoer: Boost.Odeint on the same right-hand side", ("BM_odeint",)),
    ("Planet ephemeris", ("BM_planet_ephemeris",)),
    ("Secular theory", ("BM_laplace", "BM_forced")),
    ("Disk and images", ("BM_wire", "BM_render")),
    ("Machine: single operations", ("BM_operation",)),
]


def load(path):
    with open(path) as f:
        return json.load(f)


def medians(doc):
    """run_name -> the median aggregate (or the single run without repetitions)."""
    out = {}
    for b in doc["benchmarks"]:
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                out[b["run_name"]] = b
        else:
            out.setdefault(b["run_name"], b)
    return out


def fmt(v):
    if v == 0:
        return "0"
    a = abs(v)
    if a >= 1e4 or a < 1e-3:
        return f"{v:.2e}"
    if a >= 100:
        return f"{v:.0f}"
    if a >= 10:
        return f"{v:.1f}"
    return f"{v:.3g}"


def value(b, counter):
    return b[counter] if counter else b["real_time"]


def equal_error_ratios(m):
    """Odeint's cost over keeler's at Odeint's final error: keeler's cost
    interpolated log-log between its two 64-grain runs that bracket it."""
    import math
    ours = sorted((m[r]["final_rel_error"], m[r]["us_per_particle_orbit"]) for r in m
                  if r.startswith("BM_bulirsch_stoer_orbit/") and "final_rel_error" in m[r])
    rows = []
    for r in sorted(m):
        if not r.startswith("BM_odeint") or "final_rel_error" not in m[r]:
            continue
        e, cost = m[r]["final_rel_error"], m[r]["us_per_particle_orbit"]
        for (e0, c0), (e1, c1) in zip(ours, ours[1:]):
            if e0 <= e <= e1 and e0 > 0:
                w = (math.log(e) - math.log(e0)) / (math.log(e1) - math.log(e0))
                ck = math.exp(math.log(c0) + w * (math.log(c1) - math.log(c0)))
                rows.append((e, cost / ck))
    return rows


def context_lines(doc):
    c = doc["context"]
    reps = {b.get("repetitions", 1) for b in doc["benchmarks"]}
    return [
        f"- CPU: {c.get('keeler_cpu', 'unknown')}, {c.get('num_cpus', '?')} cores; it supports "
        f"{c.get('keeler_cpu_isa', '?')}",
        f"- compiler and flags: {c.get('keeler_compiler', '?')}, `{c.get('keeler_flags', '?')}` "
        f"(the build's vector instructions: {c.get('keeler_isa', '?')}; "
        f"the lane loops run on {c.get('keeler_kernels', '?')})",
        f"- run: {c.get('date', '?')}, medians of {max(reps)} repetitions",
    ]


def page(doc):
    m = medians(doc)
    lines = [
        "# Benchmarks",
        "",
        "<!-- Generated by scripts/bench.sh from Google Benchmark's JSON; do not edit. -->",
        "",
        "Every figure below is from one run of `build/benchmarks/keeler_benchmarks` on one machine:",
        "",
        *context_lines(doc),
        "",
        "Machines differ (up to 2x between the CPUs keeler is developed on): compare",
        "ratios from one run, not figures from different pages. `bash scripts/bench.sh`",
        "regenerates this page on the machine at hand. What each benchmark does is said",
        "at the top of its source file in `benchmarks/`.",
        "",
        "## Ratios in this run",
        "",
        "| comparison | ratio |",
        "|---|---|",
    ]
    for what, num, den, counter in RATIOS:
        if num in m and den in m:
            lines.append(f"| {what} | {value(m[num], counter) / value(m[den], counter):.2f}x |")
    for e, ratio in equal_error_ratios(m):
        lines.append(f"| Bulirsch–Stoer (64 grains) against Boost.Odeint at the same worst final error, {e:.1e} | "
                     f"{ratio:.2f}x |")
    done = set()
    for title, prefixes in SECTIONS:
        runs = [r for r in m if r.startswith(prefixes) and r not in done]
        if not runs:
            continue
        done.update(runs)
        shown = [(k, h) for k, h in COUNTERS if any(k in m[r] for r in runs)]
        lines += ["", f"## {title}", "", "| benchmark | time |" + "".join(f" {h} |" for _, h in shown),
                  "|---|---|" + "---|" * len(shown)]
        for r in runs:
            b = m[r]
            cells = "".join(f" {fmt(b[k]) if k in b else ''} |" for k, _ in shown)
            lines.append(f"| `{r}` | {fmt(b['real_time'])} {b['time_unit']} |" + cells)
    return "\n".join(lines) + "\n"


def compare(before, after):
    a, b = medians(before), medians(after)
    lines = ["| benchmark | before | after | before / after |", "|---|---|---|---|"]
    for r in a:
        if r not in b:
            continue
        counter = next((k for k, _ in COUNTERS[:6] if k in a[r]), None)
        va, vb = value(a[r], counter), value(b[r], counter)
        unit = dict(COUNTERS).get(counter, a[r]["time_unit"])
        lines.append(f"| `{r}` | {fmt(va)} {unit} | {fmt(vb)} | {va / vb:.3f} |")
    return "\n".join(context_lines(after) + [""] + lines) + "\n"


# The rows of the per-build page: (what, run name, counter).
BUILD_ROWS = [
    ("Kepler drift, batched, ns per particle", "BM_kepler_drift_batch/10000", "ns_per_particle"),
    ("Wisdom–Holman step, removal on (all bound), ns per particle-step",
     "BM_wisdom_holman_step/10000/iterations:20", "ns_per_particle_step"),
    ("the same without removal (~14% a step on e >= 0.7 or unbound orbits)",
     "BM_wisdom_holman_no_removal/10000/iterations:20", "ns_per_particle_step"),
    ("no removal, 10% of the particles unbound", "BM_wisdom_holman_unbound/10/iterations:20", "ns_per_particle_step"),
    ("no removal, 50% unbound", "BM_wisdom_holman_unbound/50/iterations:20", "ns_per_particle_step"),
    ("no removal, 100% unbound", "BM_wisdom_holman_unbound/100/iterations:20", "ns_per_particle_step"),
    ("the plain scalar loop of the map (the build's flags, no dispatch)",
     "BM_wisdom_holman_scalar_reference/10000/iterations:20", "ns_per_particle_step"),
    ("Bulirsch–Stoer, 64 grains, µs per particle-orbit", "BM_bulirsch_stoer_orbit/10", "us_per_particle_orbit"),
    ("wire binning, ns per segment", "BM_wire_binning", "ns_per_segment"),
]


def builds_page(labelled):
    """labelled: [(label, doc)]; a table of BUILD_ROWS, one column per build."""
    ms = [(label, medians(doc)) for label, doc in labelled]
    lines = ["The builds, in one run on one machine:", ""]
    for label, doc in labelled:
        c = doc["context"]
        lines.append(f"- **{label}**: {c.get('keeler_compiler', '?')}, `{c.get('keeler_flags', '?')}`; "
                     f"the lane loops ran on {c.get('keeler_kernels', '?')}")
    c0 = labelled[0][1]["context"]
    lines += ["", f"CPU: {c0.get('keeler_cpu', 'unknown')}, {c0.get('num_cpus', '?')} cores "
              f"(supports {c0.get('keeler_cpu_isa', '?')}); run {c0.get('date', '?')}.", "",
              "| work | " + " | ".join(label for label, _ in labelled) + " |",
              "|---|" + "---|" * len(labelled)]
    for what, run, counter in BUILD_ROWS:
        if not all(run in m for _, m in ms):
            continue
        ref = ms[0][1][run][counter]
        cells = []
        for i, (_, m) in enumerate(ms):
            v = m[run][counter]
            cells.append(fmt(v) if i == 0 else f"{fmt(v)} ({v / ref:.2f}x)")
        lines.append(f"| {what} | " + " | ".join(cells) + " |")
    lines += ["", "In brackets: the build's figure over the first build's, for the same work."]
    # Each build's own ratios: the unbound mixes and the scalar loop against its bound step.
    step = "BM_wisdom_holman_step/10000/iterations:20"
    rows = []
    for what, run, counter in BUILD_ROWS[2:7]:
        if not all(run in m and step in m for _, m in ms):
            continue
        cells = [f"{m[run][counter] / m[step][counter]:.2f}x" for _, m in ms]
        label = ("the scalar loop over the map's step" if "scalar" in run
                 else what.replace("no removal, ", "").replace("the same ", "") + " over the bound step")
        rows.append(f"| {label} | " + " | ".join(cells) + " |")
    if rows:
        lines += ["", "| each build's ratios | " + " | ".join(label for label, _ in labelled) + " |",
                  "|---|" + "---|" * len(labelled)] + rows
    return "\n".join(lines) + "\n"


def main(argv):
    if len(argv) >= 3 and argv[1] == "--builds":
        labelled = [(a.split("=", 1)[0], load(a.split("=", 1)[1])) for a in argv[2:]]
        sys.stdout.write(builds_page(labelled))
    elif len(argv) == 4 and argv[1] == "--compare":
        sys.stdout.write(compare(load(argv[2]), load(argv[3])))
    elif len(argv) == 2:
        sys.stdout.write(page(load(argv[1])))
    else:
        sys.stderr.write(__doc__)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
