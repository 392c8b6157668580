#!/usr/bin/python3
"""kill -9 of the study database's writer (docs/study.md, "The study database
and its files"): lapsurgie-study-writer records trials one after another and
says "committed <n>" after each; it is killed with SIGKILL at random moments,
restarted on the same file each time, and after every kill the file must pass
PRAGMA integrity_check and hold every announced trial with its values (read
back through `lapsurgie-study export`); at most the trial in progress at the
kill may be missing from what the writer had started."""

import argparse
import csv
import os
import random
import signal
import sqlite3
import subprocess
import sys
import tempfile
import threading
import time


def fail(message):
    print(f"FAIL: {message}", flush=True)
    sys.exit(1)


def expected_row(n):
    return {"participant": "W01", "group": "novice", "platform": "Humanoid", "trial": n,
            "official": 1, "time_s": n / 8.0 + 1.0, "errors": [n % (e + 2) for e in range(6)]}


def exported_trials(study, db, directory):
    trials_csv = os.path.join(directory, "export_trials.csv")
    tlx_csv = os.path.join(directory, "export_tlx.csv")
    run = subprocess.run([study, "export", "--db", db, "--trials", trials_csv, "--tlx", tlx_csv],
                         capture_output=True, text=True, timeout=60)
    if run.returncode != 0:
        return None, run.stderr
    rows = {}
    with open(trials_csv, newline="") as f:
        for row in csv.DictReader(f):
            n = int(row["trial"])
            if n in rows:
                fail(f"trial {n} exported twice")
            rows[n] = {"participant": row["participant"], "group": row["group"],
                       "platform": row["platform"], "trial": n, "official": int(row["official"]),
                       "time_s": float(row["time_s"]),
                       "errors": [int(row[k]) for k in ("failed_pickup", "stretch_pegs",
                                                         "stretch_handoff", "drop", "collision",
                                                         "straw")]}
    return rows, ""


def integrity(db):
    connection = sqlite3.connect(db)
    try:
        result = connection.execute("PRAGMA integrity_check").fetchall()
        journal = connection.execute("PRAGMA journal_mode").fetchone()[0]
    finally:
        connection.close()
    if result != [("ok",)]:
        fail(f"PRAGMA integrity_check: {result}")
    if journal != "wal":
        fail(f"journal_mode is {journal}, not wal")


def one_run(writer, db, rng, known):
    """Starts the writer, kills it at a random moment; returns its announced numbers."""
    process = subprocess.Popen([writer, db], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True, bufsize=1)
    lines = []
    first_commit = threading.Event()

    def read():
        for line in process.stdout:
            lines.append(line.strip())
            if line.startswith("committed"):
                first_commit.set()

    reader = threading.Thread(target=read)
    reader.start()
    early = rng.random() < 0.25
    if early:
        # Anywhere from opening the file (creating the schema) to the first trials.
        delay = rng.uniform(0.0, 0.02)
    else:
        if not first_commit.wait(60):
            process.kill()
            fail(f"the writer committed nothing in 60 s: {process.stderr.read()}")
        delay = rng.uniform(0.0, 0.25)
    time.sleep(delay)
    if process.poll() is not None:
        fail(f"the writer stopped by itself (exit {process.returncode}): {process.stderr.read()}")
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    reader.join()
    process.stderr.close()
    if process.returncode != -signal.SIGKILL:
        fail(f"the writer ended with {process.returncode}, not SIGKILL")
    resumed = [int(l.split()[2]) for l in lines if l.startswith("resuming after")]
    committed = [int(l.split()[1]) for l in lines if l.startswith("committed")]
    if resumed:
        start = resumed[0]
        last_before = max(known, default=0)
        # The previous run's announced trials are all there; at most its one
        # unannounced trial (committed, then killed before saying so) beyond.
        if not last_before <= start <= last_before + 1:
            fail(f"the writer resumed after trial {start}, but trial {last_before} was the last "
                 "announced: " + ("an announced trial was lost" if start < last_before
                                  else "more than the trial in progress appeared"))
        if committed != list(range(start + 1, start + 1 + len(committed))):
            fail(f"the writer's announcements are not consecutive from {start + 1}: {committed[:5]}…")
    return early, delay, committed


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--writer", required=True)
    parser.add_argument("--study", required=True)
    parser.add_argument("--kills", type=int, default=8)
    parser.add_argument("--seed", type=int, default=None)
    args = parser.parse_args()
    seed = args.seed if args.seed is not None else int.from_bytes(os.urandom(4), "little")
    print(f"seed {seed} (repeat with --seed {seed})", flush=True)
    rng = random.Random(seed)
    with tempfile.TemporaryDirectory(prefix="lapsurgie-kill9-") as directory:
        db = os.path.join(directory, "study.sqlite")
        announced = []  # every "committed <n>" the writer said
        kept = set()    # trials committed but killed before being announced
        for round_number in range(1, args.kills + 1):
            early, delay, committed = one_run(args.writer, db, rng, set(announced) | kept)
            announced += committed
            integrity_checked = os.path.exists(db)
            if integrity_checked:
                integrity(db)
            rows, why = exported_trials(args.study, db, directory)
            if rows is None:
                # Killed before the study was created: acceptable only if nothing was promised.
                if announced or kept:
                    fail(f"kill {round_number}: lapsurgie-study export refused: {why}")
                print(f"kill {round_number}: {delay * 1000:.1f} ms after start, before the study "
                      f"existed ({why.strip()})", flush=True)
                continue
            for n in announced:
                if n not in rows:
                    fail(f"kill {round_number}: trial {n} was announced as committed but is not in "
                         "the database")
                if rows[n] != expected_row(n):
                    fail(f"kill {round_number}: trial {n} is {rows[n]}, not {expected_row(n)}")
            last = max(set(announced) | kept, default=0)
            extra = sorted(set(rows) - set(announced) - kept)
            if extra not in ([], [last + 1]):
                fail(f"kill {round_number}: trials {extra[:5]} are in the database beyond the "
                     f"announced ones (last {last}); only the one in progress, {last + 1}, may be")
            kept |= set(extra)
            if sorted(rows) != list(range(1, len(rows) + 1)):
                fail(f"kill {round_number}: the stored trials are not 1..{len(rows)}")
            print(f"kill {round_number}: {'early, ' if early else ''}{delay * 1000:.1f} ms, "
                  f"{len(committed)} announced this run, {len(rows)} stored, integrity ok"
                  + (", the trial in progress was committed" if extra else ""), flush=True)
        if len(announced) == 0:
            fail("no trial was ever announced: the kills proved nothing")
    print(f"OK: {args.kills} kills, {len(announced)} announced trials all kept", flush=True)


if __name__ == "__main__":
    main()
