#!/usr/bin/env python3
"""At which step two algorithms' runs of the same scene and seed first differ.

    /usr/bin/python3 docs/data/study-ur5e/divergence.py STUDY_DIR A B [SEEDS]

Reads STUDY_DIR/runs/<algorithm>/<scene>/<seed>.csv for every scene of the study and prints,
per scene, the median over the seeds of the number of steps both runs made with identical
sensings (the same energy and explored volume at every sensing of those steps) and of the
steps each run made in all. Identical steps mean both planners chose the same path to the same
configuration.
"""
import pathlib
import statistics
import sys


def steps(path):
    """The sensings of the run, grouped by step: {step: [(energy, explored), ...]}."""
    rows = {}
    header = True
    for line in path.read_text().splitlines():
        if line.startswith("#"):
            continue
        if header:
            header = False
            continue
        energy, explored, _t, step = line.split(",")
        rows.setdefault(int(step), []).append((energy, explored))
    return rows


def main():
    if len(sys.argv) not in (4, 5):
        sys.exit(__doc__)
    study, a, b = pathlib.Path(sys.argv[1]), sys.argv[2], sys.argv[3]
    seeds = None
    if len(sys.argv) == 5:
        lo, _, hi = sys.argv[4].partition("-")
        seeds = range(int(lo), int(hi or lo) + 1)
    print(f"| scene | runs | identical steps of {a} and {b} (median, min–max) | steps of {a} | steps of {b} |")
    print("|---|---|---|---|---|")
    for scene_dir in sorted((study / "runs" / a).iterdir()):
        same, na, nb = [], [], []
        for fa in sorted(scene_dir.glob("*.csv"), key=lambda p: int(p.stem)):
            if seeds is not None and int(fa.stem) not in seeds:
                continue
            fb = study / "runs" / b / scene_dir.name / fa.name
            if not fb.is_file():
                continue
            sa, sb = steps(fa), steps(fb)
            k = 0
            while k + 1 in sa and k + 1 in sb and sa[k + 1] == sb[k + 1]:
                k += 1
            same.append(k)
            na.append(max(sa))
            nb.append(max(sb))
        if same:
            print(f"| {scene_dir.name} | {len(same)} | {statistics.median(same):g} ({min(same)}–{max(same)}) "
                  f"| {statistics.median(na):g} | {statistics.median(nb):g} |")


if __name__ == "__main__":
    main()
