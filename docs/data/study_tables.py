#!/usr/bin/env python3
"""The tables of docs/results.md's study section, from a finished study directory.

    /usr/bin/python3 docs/data/study_tables.py DIR [--budgets 1,2.5,5,10,20,30]

Per scene: each algorithm's mean explored volume ± the half-width of its 95 % confidence
interval at each budget [energy units of the study], the energy at which its mean curve first
reaches 90 / 95 / 99 % of the scene's explorable volume ("–": not within the study's axis),
scans per run, its runs' stop reasons and the largest torque ratio of any of its runs; the
largest mean at each budget in bold. Everything is read from DIR/results.json.
"""
import argparse
import json
import pathlib

NAMES = {
    "exp_tau_rrt_star": "EXP-τ-RRT\\*",
    "exp_tau_rrt": "EXP-τ-RRT",
    "exp_d_rrt_star": "EXP-d-RRT\\*",
    "exp_tau_rrt_star_v": "EXP-τ-RRT\\*-v",
    "rf": "RF",
    "mer_cspace": "MER",
    "mer": "MER (workspace)",
    "set": "SET",
    "cov": "COV",
}
STOPS = {
    "energy_budget": "budget",
    "no_informative_configuration": "no informative configuration",
    "completed": "whole path",
}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir")
    ap.add_argument("--budgets", default="1,2.5,5,10,20,30")
    args = ap.parse_args()
    budgets = [float(b) for b in args.budgets.split(",")]
    r = json.loads((pathlib.Path(args.dir) / "results.json").read_text())
    d = r["definition"]
    n_seeds = len(d["seeds"])
    curves = {(c["algorithm"], c["scene"]): c for c in r["curves"]}
    points = {k: {p["budget"]: p for p in c["points"]} for k, c in curves.items()}
    thresholds = {(t["algorithm"], t["scene"], t["fraction"]): t for t in r["thresholds"]}
    runs = {}
    for run in r["runs"]:
        runs.setdefault((run["algorithm"], run["scene"]), []).append(run)
    for b in budgets:
        if any(b not in p for p in points.values()):
            raise SystemExit(f"budget {b:g} is not on the study's grid")
    print(f"{n_seeds} seeds; energies in units of {r['energy_unit']['value']:.1f} N²·m²·s.")
    for scene in d["scenes"]:
        ref = r["reference_volume"][scene]
        print(f"\n| {scene} (explorable {ref:.2f} m³) | "
              + " | ".join(f"J ≤ {b:g}" for b in budgets)
              + " | J for 90 / 95 / 99 % | scans | stops | max τ ratio |")
        print("|" + "---|" * (len(budgets) + 5))
        best = {b: max(points[(a, scene)][b]["mean"] for a in d["algorithms"]) for b in budgets}
        for a in d["algorithms"]:
            cells = [NAMES.get(a, a)]
            for b in budgets:
                p = points[(a, scene)][b]
                text = f"{p['mean']:.2f} ± {p['ci95']:.2f}"
                cells.append(f"**{text}**" if p["mean"] == best[b] else text)
            reach = []
            for f in (0.9, 0.95, 0.99):
                t = thresholds.get((a, scene, f))
                reach.append(f"{t['budget']:.1f}" if t and t["reached"] else "–")
            cells.append(" / ".join(reach))
            rs = runs[(a, scene)]
            cells.append(f"{sum(x['scans'] for x in rs) / len(rs):.0f}")
            stops = {}
            for x in rs:
                stops[x["stop_reason"]] = stops.get(x["stop_reason"], 0) + 1
            cells.append(", ".join(f"{STOPS.get(k, k)} {v}" for k, v in sorted(stops.items())))
            cells.append(f"{max(x['max_torque_ratio'] for x in rs):.2f}")
            print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
