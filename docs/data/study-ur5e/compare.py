#!/usr/bin/env python3
"""The UR5e study beside arm6's on the same seeds: one Markdown table per scene pair.

    /usr/bin/python3 docs/data/study-ur5e/compare.py ARM6_DIR UR5E_DIR

ARM6_DIR and UR5E_DIR are finished study directories (results.json) with the same algorithms
and seeds, their scenes paired in the order of their definitions; compare.sh makes ARM6_DIR from seeds 1-10 of docs/data/study-default.
Volumes are means +- 95 % CI over the seeds at a budget in each robot's own energy unit (its
holding energy, so a unit is a second of holding that robot still); "% expl." is the mean at
30 units over the scene's explorable volume for that robot.
"""
import json
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent))
from study_tables import NAMES  # noqa: E402  (docs/data/study_tables.py)


def load(d):
    r = json.loads((pathlib.Path(d) / "results.json").read_text())
    curves = {(c["algorithm"], c["scene"]): {p["budget"]: p for p in c["points"]} for c in r["curves"]}
    runs = {}
    for run in r["runs"]:
        runs.setdefault((run["algorithm"], run["scene"]), []).append(run)
    return r, curves, runs


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    studies = [load(d) for d in sys.argv[1:]]
    (ra, ca, na), (rb, cb, nb) = studies
    algorithms = ra["definition"]["algorithms"]
    assert algorithms == rb["definition"]["algorithms"], "the studies' algorithms differ"
    assert ra["definition"]["seeds"] == rb["definition"]["seeds"], "the studies' seeds differ"
    # the scenes pair up in the order of each study's definition (E1 with ur5e_E1, ...)
    for sa, sb in zip(ra["definition"]["scenes"], rb["definition"]["scenes"]):
        refa, refb = ra["reference_volume"][sa], rb["reference_volume"][sb]
        print(f"\n**{sa} (arm6, explorable {refa:.2f} m³) and {sb} (UR5e, explorable {refb:.2f} m³)**\n")
        head = ["algorithm"]
        for b in (2.5, 5.0, 10.0, 30.0):
            head += [f"V({b:g} u) arm6", f"V({b:g} u) UR5e"]
        head += ["% expl. arm6 / UR5e", "scans arm6 / UR5e", "max τ ratio arm6 / UR5e"]
        print("| " + " | ".join(head) + " |")
        print("|" + "---|" * len(head))
        for a in algorithms:
            cells = [NAMES.get(a, a)]
            for b in (2.5, 5.0, 10.0, 30.0):
                for c, s in ((ca, sa), (cb, sb)):
                    p = c[(a, s)][b]
                    cells.append(f"{p['mean']:.2f} ± {p['ci95']:.2f}")
            fa = 100 * ca[(a, sa)][30.0]["mean"] / refa
            fb = 100 * cb[(a, sb)][30.0]["mean"] / refb
            cells.append(f"{fa:.0f} / {fb:.0f}")
            runs_a, runs_b = na[(a, sa)], nb[(a, sb)]
            scans = [sum(x["scans"] for x in r) / len(r) for r in (runs_a, runs_b)]
            cells.append(f"{scans[0]:.0f} / {scans[1]:.0f}")
            tau = [max(x["max_torque_ratio"] for x in r) for r in (runs_a, runs_b)]
            cells.append(f"{tau[0]:.2f} / {tau[1]:.2f}")
            print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
