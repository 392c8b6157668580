#!/usr/bin/python3
"""lapsurgie-study report against numpy and SciPy (docs/study.md, "Statistics
and the report").

Generates, with a seeded RNG, an independent data set shaped like the paper's
study (10 novices + 4 surgeons; Humanoid, dVRK and Manual; 2 training and 8
official trials per platform; one novice never did Manual), writes the trials
and questionnaire CSVs, imports them with `lapsurgie-study import`, and checks
every figure of `report --format json` against numpy (ddof=1) and
scipy.stats.ttest_rel to 1e-6; then that the csv report holds the same numbers
and the markdown report prints them.
"""

import argparse
import csv
import io
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np
from scipy import stats

PLATFORMS = ["Humanoid", "dVRK", "Manual"]
GROUPS = ["novice", "surgeon"]
WEIGHTS = {"failed_pickup": 2, "stretch_pegs": 2, "stretch_handoff": 4,
           "drop": 5, "collision": 3, "straw": 3}
TYPES = list(WEIGHTS)
ITEMS = ["mental", "physical", "accuracy", "feedback", "overall"]
ERROR_LABELS = {"failed_pickup": "Failed pick-up", "stretch_pegs": "Stretch ring on pegs",
                "stretch_handoff": "Stretch ring during hand-off",
                "drop": "Drop ring outside the pegs",
                "collision": "Collision with pegs, ground or the other tool",
                "straw": "Straw displacement"}
ITEM_LABELS = {"mental": "Mental demand", "physical": "Physical demand",
               "accuracy": "Motion accuracy", "feedback": "Feedback quality",
               "overall": "Overall performance"}
MISSING = ("N07", "Manual")  # exercises the pairing: N07 has no Manual data

# Realistic magnitudes: seconds per peg-transfer trial and errors per trial.
TIME_S = {("novice", "Humanoid"): 210.0, ("novice", "dVRK"): 150.0, ("novice", "Manual"): 120.0,
          ("surgeon", "Humanoid"): 160.0, ("surgeon", "dVRK"): 110.0, ("surgeon", "Manual"): 70.0}
RATE = {"Humanoid": [0.8, 0.5, 0.4, 0.3, 1.2, 0.4], "dVRK": [0.5, 0.3, 0.2, 0.2, 0.7, 0.3],
        "Manual": [0.3, 0.2, 0.1, 0.2, 0.5, 0.2]}
TLX_MEAN = {"Humanoid": [6.5, 5.0, 5.5, 5.0, 6.0], "dVRK": [5.0, 3.5, 7.0, 6.5, 7.0],
            "Manual": [4.0, 5.5, 7.5, 8.0, 7.5]}


def generate(rng):
    participants = [(f"N{i:02d}", "novice") for i in range(1, 11)]
    participants += [(f"S{i:02d}", "surgeon") for i in range(1, 5)]
    trials, tlx = [], []
    for code, group in participants:
        skill = rng.normal(1.0, 0.15)  # a participant's own speed factor
        for platform in [PLATFORMS[k] for k in rng.permutation(3)]:
            if (code, platform) == MISSING:
                continue
            for official, count in ((0, 2), (1, 8)):
                for number in range(1, count + 1):
                    learning = 1.4 if not official else 1.0 - 0.02 * number
                    time_s = TIME_S[(group, platform)] * skill * learning * rng.lognormal(0, 0.2)
                    rate = np.array(RATE[platform]) * (0.6 if group == "surgeon" else 1.0)
                    errors = rng.poisson(rate * (3.0 if not official else 1.0))
                    trials.append({"participant": code, "group": group, "platform": platform,
                                   "trial": number, "official": official,
                                   "time_s": round(float(time_s), 2),
                                   **{t: int(e) for t, e in zip(TYPES, errors)}})
            scores = np.clip(np.rint(rng.normal(TLX_MEAN[platform], 1.5)), 1, 10)
            tlx.append({"participant": code, "platform": platform,
                        **{item: int(s) for item, s in zip(ITEMS, scores)}})
    return dict(participants), trials, tlx


def write_csv(path, rows, columns):
    with open(path, "w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, fieldnames=columns, lineterminator="\n")
        writer.writeheader()
        writer.writerows(rows)


def sample(values):
    values = np.asarray(values, dtype=float)
    mean = float(np.mean(values)) if len(values) else None
    sd = float(np.std(values, ddof=1)) if len(values) > 1 else None
    return {"mean": mean, "sd": sd}


def expected_figures(groups_of, trials, tlx):
    official = [t for t in trials if t["official"] == 1]
    for t in official:
        t["error"] = sum(WEIGHTS[k] * t[k] for k in TYPES)
    out = {"weights": dict(WEIGHTS), "groups": {}, "error_types": {}, "tlx": {}}
    for group in GROUPS:
        cells = {p: [t for t in official if groups_of[t["participant"]] == group
                     and t["platform"] == p] for p in PLATFORMS}
        cells = {p: rows for p, rows in cells.items() if rows}
        if not cells:
            continue
        means = {p: {} for p in cells}
        for p, rows in cells.items():
            for code in sorted({r["participant"] for r in rows}):
                mine = [r for r in rows if r["participant"] == code]
                means[p][code] = (np.mean([r["error"] for r in mine]),
                                  np.mean([r["time_s"] for r in mine]))
        out["groups"][group] = {}
        for p, rows in cells.items():
            entry = {"trials": len(rows), "participants": len(means[p]),
                     "error": sample([r["error"] for r in rows]),
                     "time_s": sample([r["time_s"] for r in rows]), "p_error": {}, "p_time": {}}
            for other in cells:
                if other == p:
                    continue
                codes = sorted(set(means[p]) & set(means[other]))
                for which, name in ((0, "p_error"), (1, "p_time")):
                    a = [means[p][c][which] for c in codes]
                    b = [means[other][c][which] for c in codes]
                    d = np.subtract(a, b)
                    defined = len(codes) >= 2 and np.any(d != d[0])
                    entry[name][other] = float(stats.ttest_rel(a, b).pvalue) if defined else None
            out["groups"][group][p] = entry
    for p in PLATFORMS:
        rows = [t for t in official if t["platform"] == p]
        if rows:
            out["error_types"][p] = {k: sample([r[k] for r in rows]) for k in TYPES}
        answers = [q for q in tlx if q["platform"] == p]
        if answers:
            out["tlx"][p] = {i: sample([q[i] for q in answers]) for i in ITEMS}
    return out


class Checker:
    def __init__(self):
        self.failures = []
        self.checked = 0

    def close(self, where, got, want):
        self.checked += 1
        if want is None or got is None:
            if got is not want:
                self.failures.append(f"{where}: got {got!r}, want {want!r}")
            return
        if not math.isclose(got, want, rel_tol=1e-6, abs_tol=1e-12):
            self.failures.append(f"{where}: got {got!r}, want {want!r}")

    def equal(self, where, got, want):
        self.checked += 1
        if got != want:
            self.failures.append(f"{where}: got {got!r}, want {want!r}")


def compare(check, where, got, want):
    """Walks the expected tree; keys must match exactly, numbers within 1e-6."""
    if isinstance(want, dict):
        if not isinstance(got, dict):
            check.failures.append(f"{where}: got {got!r}, want an object")
            return
        check.equal(f"{where} keys", list(got), list(want))
        for k in want:
            if k in got:
                compare(check, f"{where}.{k}", got[k], want[k])
    elif isinstance(want, int) and not isinstance(want, bool):
        check.equal(where, got, want)
    else:
        check.close(where, got, want)


def flatten(report):
    """The figures as the csv report names them."""
    rows = {}
    for k, w in report["weights"].items():
        rows[("weights", "", "", "", k, "weight")] = w
    for g, platforms in report["groups"].items():
        for p, e in platforms.items():
            rows[("groups", g, p, "", "", "trials")] = e["trials"]
            rows[("groups", g, p, "", "", "participants")] = e["participants"]
            for figure in ("error", "time_s"):
                for s in ("mean", "sd"):
                    rows[("groups", g, p, "", "", f"{figure}_{s}")] = e[figure][s]
            for name in ("p_error", "p_time"):
                for other, value in e[name].items():
                    rows[("groups", g, p, other, "", name)] = value
    for section in ("error_types", "tlx"):
        for p, items in report[section].items():
            for item, ms in items.items():
                for s in ("mean", "sd"):
                    rows[(section, "", p, "", item, s)] = ms[s]
    return rows


def md_mean_sd(ms):
    if ms["mean"] is None:
        return "—"
    return f"{ms['mean']:.2f} ± " + ("—" if ms["sd"] is None else f"{ms['sd']:.2f}")


def md_p(p):
    if p is None:
        return "—"
    return "< 0.001" if p < 0.001 else f"{p:#.3g}"


def markdown_rows(report):
    rows = []
    for g, platforms in report["groups"].items():
        present = list(platforms)
        for p, e in platforms.items():
            cells = [p, str(e["trials"]), str(e["participants"]),
                     md_mean_sd(e["error"]), md_mean_sd(e["time_s"])]
            for name in ("p_error", "p_time"):
                cells += [md_p(e[name][o]) if o in e[name] else "—" for o in present]
            rows.append((f"Table II {g} {p}", cells))
    for k in TYPES:
        cells = [ERROR_LABELS[k], str(WEIGHTS[k])]
        cells += [md_mean_sd(report["error_types"][p][k]) for p in report["error_types"]]
        rows.append((f"Table III {k}", cells))
    for i in ITEMS:
        rows.append((f"questionnaire {i}",
                     [ITEM_LABELS[i]] + [md_mean_sd(report["tlx"][p][i]) for p in report["tlx"]]))
    return [(name, "| " + " | ".join(cells) + " |") for name, cells in rows]


def run(command):
    result = subprocess.run(command, capture_output=True, text=True, timeout=120, check=False)
    if result.returncode != 0:
        sys.exit(f"FAIL: {' '.join(command)} exited {result.returncode}\n{result.stderr}")
    return result.stdout


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--study", required=True, help="the lapsurgie-study program")
    parser.add_argument("--seed", type=int, default=20261224)
    parser.add_argument("--work", help="folder for the CSVs and the database (default: temporary)")
    args = parser.parse_args()
    print(f"seed {args.seed} (rerun with --seed {args.seed})")

    work = args.work or tempfile.mkdtemp(prefix="study_vs_scipy_")
    os.makedirs(work, exist_ok=True)
    trials_csv, tlx_csv, db = (os.path.join(work, n) for n in ("trials.csv", "tlx.csv", "study.db"))
    for stale in (db, db + "-wal", db + "-shm"):
        if os.path.exists(stale):
            os.remove(stale)

    groups_of, trials, tlx = generate(np.random.default_rng(args.seed))
    write_csv(trials_csv, trials, ["participant", "group", "platform", "trial", "official",
                                   "time_s"] + TYPES)
    write_csv(tlx_csv, tlx, ["participant", "platform"] + ITEMS)
    want = expected_figures(groups_of, trials, tlx)
    pairs = want["groups"]["novice"]["Humanoid"]
    assert want["groups"]["novice"]["Manual"]["participants"] == 9, "the pairing case is missing"
    assert all(v is not None for v in pairs["p_error"].values()), "p-values must be defined"

    run([args.study, "import", "--db", db, "--trials", trials_csv, "--tlx", tlx_csv])
    check = Checker()
    report = json.loads(run([args.study, "report", "--db", db, "--format", "json"]))
    compare(check, "json", report, want)

    table = list(csv.reader(io.StringIO(run([args.study, "report", "--db", db,
                                             "--format", "csv"]))))
    check.equal("csv header", table[0],
                ["section", "group", "platform", "other", "item", "statistic", "value"])
    got_rows = {}
    for line, fields in enumerate(table[1:], start=2):
        if len(fields) != 7:
            check.failures.append(f"csv line {line}: {len(fields)} fields, want 7")
            continue
        if tuple(fields[:6]) in got_rows:
            check.failures.append(f"csv line {line}: {fields[:6]} repeated")
        got_rows[tuple(fields[:6])] = None if fields[6] == "" else float(fields[6])
    want_rows = flatten(want)
    check.equal("csv figures", sorted(got_rows), sorted(want_rows))
    json_rows = flatten(report)
    for name, value in want_rows.items():
        if name in got_rows:
            check.close(f"csv {','.join(name)}", got_rows[name], value)
            check.equal(f"csv {','.join(name)} = json", got_rows[name], json_rows.get(name))

    markdown = run([args.study, "report", "--db", db, "--format", "markdown"])
    # Formatted from the program's own figures (checked above): a mean that
    # falls on a rounding boundary must not depend on the summation order.
    for name, line in markdown_rows(report):
        check.checked += 1
        if line not in markdown.splitlines():
            check.failures.append(f"markdown {name}: no row {line!r}")

    if check.failures:
        print("\n".join(check.failures[:50]))
        print(f"FAIL: {len(check.failures)} of {check.checked} checks (seed {args.seed}); "
              f"data in {work}")
        return 1
    print(f"ok: {check.checked} checks against numpy/SciPy (seed {args.seed})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
