#!/usr/bin/env python3
"""Sensitivity of the baselines' main parameters on E1: one Markdown table from the studies
in this directory (one per <algorithm>-<parameter>-<value>, made by run.sh).

    /usr/bin/python3 docs/data/sensitivity-e1/table.py [DIR]
"""
import json
import pathlib
import sys

BUDGETS = [2.5, 5.0, 10.0, 20.0, 30.0]


def volume_at(curve, budget):
    for p in curve["points"]:
        if abs(p["budget"] - budget) < 1e-9:
            return p
    raise KeyError(budget)


def main():
    here = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).parent)
    rows = []
    for d in sorted(here.iterdir()):
        f = d / "results.json"
        if not f.is_file():
            continue
        r = json.loads(f.read_text())
        (alg,) = r["definition"]["algorithms"]
        params = r["definition"]["params"]
        # one parameter varied; the reference study (EXP-tau-RRT*) has none
        ((name, value),) = params.items() if params else (("(defaults)", "nan"),)
        curve = next(c for c in r["curves"] if c["algorithm"] == alg)
        runs = r["runs"]
        stops = {}
        for run in runs:
            stops[run["stop_reason"]] = stops.get(run["stop_reason"], 0) + 1
        rows.append((alg, name, float(value), curve, runs, stops, r["reference_volume"]["E1"]))
    # the baselines by parameter value, the reference last
    rows.sort(key=lambda t: (t[0] == "exp_tau_rrt_star", t[0], t[1], t[2]))
    head = ["algorithm", "parameter", "value", "n"] + [f"V({b:g} u) [m³]" for b in BUDGETS]
    head += ["scans", "stop reasons"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for alg, name, value, curve, runs, stops, ref in rows:
        cells = [alg, name, "" if value != value else f"{value:g}", str(len(runs))]
        for b in BUDGETS:
            p = volume_at(curve, b)
            cells.append(f"{p['mean']:.2f} ± {p['ci95']:.2f}")
        cells.append(f"{sum(run['scans'] for run in runs) / len(runs):.0f}")
        cells.append(", ".join(f"{k} {v}" for k, v in sorted(stops.items())))
        print("| " + " | ".join(cells) + " |")
    print()
    print(f"Mean ± 95 % CI over the seeds; E1's explorable volume (the thresholds' reference) is "
          f"{rows[0][6]:.2f} m³." if rows else "no studies found")
    ref = [t for t in rows if t[0] == "exp_tau_rrt_star"]
    if not ref:
        return
    print()
    print("| budget [u] | best baseline setting | its mean [m³] | EXP-τ-RRT\\* mean − CI [m³] | below |")
    print("|---|---|---|---|---|")
    for b in BUDGETS:
        r = volume_at(ref[0][3], b)
        best = max((t for t in rows if t[0] != "exp_tau_rrt_star"),
                   key=lambda t: volume_at(t[3], b)["mean"])
        m = volume_at(best[3], b)["mean"]
        lo = r["mean"] - r["ci95"]
        print(f"| {b:g} | {best[0]} {best[1]}={best[2]:g} | {m:.2f} | {lo:.2f} | "
              f"{'yes' if m < lo else 'no'} |")


if __name__ == "__main__":
    main()
