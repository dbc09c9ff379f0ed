#!/usr/bin/env python3
"""What tau-RRT* and d-RRT* planned in energy tables (`tauex experiment energy-table`): per
table, how often the two planners returned the same path, how often tau-RRT*'s path has the
lower ISTA, the median ratios tau/d of ISTA and of the true energy, and the share of ISTA's
static part (|g|^2 at its samples) in the d-RRT* paths' ISTA. A Markdown table. (A table
whose results.json has no "ista" key was made with ISTA's defaults, m = 5 and dt = 0.1 s.)

    /usr/bin/python3 docs/data/energy_table_paths.py DIR...
"""
import json
import pathlib
import sys

import pandas as pd


def main():
    print("| table | robot | K | ISTA Δt [s] | same path | τ's ISTA lower | ISTA τ/d | "
          "energy τ/d at 1 rad/s | static share of ISTA (d) | energy × speed, fastest / slowest "
          "| saving at 1 rad/s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for arg in sys.argv[1:]:
        d = pathlib.Path(arg)
        r = json.loads((d / "results.json").read_text())
        paths = pd.read_csv(d / "instances.csv")
        both = paths.groupby("instance").found.transform("min") == 1
        paths = paths[both]
        tau = paths[paths.planner == "tau"].set_index("instance")
        dd = paths[paths.planner == "d"].set_index("instance")
        same = int(((tau.ed - dd.ed).abs() < 1e-9).sum())
        lower = int((tau.ista < dd.ista).sum())
        row = next(x for x in r["rows"] if abs(x["speed"] - 1.0) < 1e-9)
        # how far the d-RRT* paths' mean energy is from the pure holding law E ∝ 1 / speed
        slow, fast = r["rows"][0], r["rows"][-1]
        growth = (fast["energy_d"] * fast["speed"]) / (slow["energy_d"] * slow["speed"])
        print(f"| `{d.name}` | {r['robot']} | {r['iterations']} | {r.get('ista', {}).get('dt', 0.1):g} | "
              f"{same} of {len(tau)} | {lower} of {len(tau)} | "
              f"{(tau.ista / dd.ista).median():.3f} | "
              f"{(tau.energy_1 / dd.energy_1).median():.3f} | "
              f"{(dd.ista_static / dd.ista).median():.2f} | {growth:.3f} | "
              f"{row['saving_pct']:.1f} % (p {row['p_value']:.2g}) |")


if __name__ == "__main__":
    main()
