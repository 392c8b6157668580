#!/usr/bin/python3
"""lapsurgie-study as a program (docs/study.md, "lapsurgie-study"): import then
export reproduces a canonical file byte for byte; a bad row is refused with its
file, line, column and rule and nothing of it (nor of the other file) is
imported; the database refuses what the CSV rules refuse even from another
writer; exit codes 0, 1 and 2; the report's JSON shape."""

import argparse
import json
import os
import sqlite3
import subprocess
import sys
import tempfile

TRIALS_HEADER = ("participant,group,platform,trial,official,time_s,failed_pickup,stretch_pegs,"
                 "stretch_handoff,drop,collision,straw\n")
TLX_HEADER = "participant,platform,mental,physical,accuracy,feedback,overall\n"

# Canonical: the contract's column order, LF, shortest round-trip decimals, rows
# in the order recorded (not sorted), training and official trials mixed.
CANONICAL_TRIALS = TRIALS_HEADER + "".join([
    "S01,surgeon,dVRK,1,0,45.25,0,0,0,0,1,0\n",
    "N01,novice,Humanoid,1,0,120.5,2,1,0,1,0,0\n",
    "N01,novice,Humanoid,2,0,98.125,1,0,0,0,0,1\n",
    "N01,novice,Humanoid,1,1,61.3,0,1,1,0,2,0\n",
    "N01,novice,Manual,1,1,0.1,0,0,0,0,0,0\n",
    "S01,surgeon,dVRK,1,1,33.333333333333336,0,0,0,0,0,0\n",
    "N02,novice,Humanoid,1,1,1e-05,10,20,30,40,50,60\n",
    "N02,novice,dVRK,1,1,123456.789,0,0,0,0,0,0\n",
    "S01,surgeon,Humanoid,1,1,5e+20,0,0,0,0,0,0\n",
])
CANONICAL_TLX = TLX_HEADER + "".join([
    "N01,Humanoid,1,10,5.5,7.25,3\n",
    "S01,dVRK,2.2,3.3,4.4,5.5,6.6\n",
    "N02,Manual,9.999999999999998,1.0000000000000002,8,8,8\n",
])


def fail(message):
    print(f"FAIL: {message}", flush=True)
    sys.exit(1)


def say(message):
    print(f"ok: {message}", flush=True)


def run(study, *args, expect):
    result = subprocess.run([study, *args], capture_output=True, text=True, timeout=60)
    if result.returncode != expect:
        fail(f"lapsurgie-study {' '.join(args)}: exit {result.returncode}, expected {expect}\n"
             f"stdout: {result.stdout}\nstderr: {result.stderr}")
    return result


def write(path, text):
    with open(path, "w", newline="") as f:
        f.write(text)
    return path


def read(path):
    with open(path, newline="") as f:
        return f.read()


def counts(db):
    if not os.path.exists(db):
        return None
    connection = sqlite3.connect(db)
    try:
        tables = {name for (name,) in connection.execute("SELECT name FROM sqlite_master")}
        if "trials" not in tables:
            return (0, 0, 0)
        return tuple(connection.execute(f"SELECT count(*) FROM {table}").fetchone()[0]
                     for table in ("participants", "trials", "questionnaires"))
    finally:
        connection.close()


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--study", required=True)
    study = parser.parse_args().study
    with tempfile.TemporaryDirectory(prefix="lapsurgie-study-cli-") as d:
        p = lambda name: os.path.join(d, name)  # noqa: E731
        trials = write(p("trials.csv"), CANONICAL_TRIALS)
        tlx = write(p("tlx.csv"), CANONICAL_TLX)

        # Round trip, byte for byte.
        db = p("study.sqlite")
        out = run(study, "import", "--db", db, "--trials", trials, "--tlx", tlx, expect=0)
        if "imported 3 participants, 9 trials and 3 questionnaires" not in out.stdout:
            fail(f"import said: {out.stdout}")
        run(study, "export", "--db", db, "--trials", p("out.csv"), "--tlx", p("out_tlx.csv"),
            expect=0)
        if read(p("out.csv")) != CANONICAL_TRIALS:
            fail(f"exported trials differ from the imported file:\n{read(p('out.csv'))}")
        if read(p("out_tlx.csv")) != CANONICAL_TLX:
            fail(f"exported questionnaires differ:\n{read(p('out_tlx.csv'))}")
        say("import then export reproduces both canonical files byte for byte")

        # The same values from a file with another column order, CRLF, a BOM and quotes.
        columns = TRIALS_HEADER.strip().split(",")
        order = list(reversed(range(len(columns))))
        lines = [",".join(columns[i] for i in order)]
        for line in CANONICAL_TRIALS.splitlines()[1:]:
            fields = line.split(",")
            lines.append(",".join(f'"{fields[i]}"' if i == 0 else fields[i] for i in order))
        messy = write(p("messy.csv"), "\ufeff" + "\r\n".join(lines) + "\r\n\r\n")
        run(study, "import", "--db", p("messy.sqlite"), "--trials", messy, "--study", "s2", expect=0)
        run(study, "export", "--db", p("messy.sqlite"), "--study", "s2", "--trials", p("m.csv"),
            "--tlx", p("m_tlx.csv"), expect=0)
        if read(p("m.csv")) != CANONICAL_TRIALS:
            fail(f"a reordered CRLF/BOM/quoted file exported as\n{read(p('m.csv'))}")
        if read(p("m_tlx.csv")) != TLX_HEADER:
            fail("a study without questionnaires exported some")
        say("any column order, BOM, CRLF, blank lines and quotes give the same values")

        # A bad row on line 5: refused with file, line, column and rule; nothing imported.
        bad_lines = CANONICAL_TRIALS.splitlines(keepends=True)
        bad_lines[4] = "N01,novice,humanoid,2,1,61.3,0,0,0,0,0,0\n"
        bad = write(p("bad.csv"), "".join(bad_lines))
        fresh = p("fresh.sqlite")
        out = run(study, "import", "--db", fresh, "--trials", bad, "--tlx", tlx, expect=1)
        wanted = (f"{bad}:5: column 'platform': must be Humanoid, dVRK or Manual "
                  "(got 'humanoid')")
        if wanted not in out.stderr:
            fail(f"stderr lacks '{wanted}':\n{out.stderr}")
        if counts(fresh) not in (None, (0, 0, 0)):
            fail(f"a refused file left rows: {counts(fresh)}")
        say("a bad trials row is refused with file:line, column and rule; nothing imported")

        # Good trials, a bad questionnaire: neither file is imported.
        bad_tlx = write(p("bad_tlx.csv"), TLX_HEADER + "N01,Humanoid,5,5,5,5,5\nN01,dVRK,5,11,5,5,5\n")
        out = run(study, "import", "--db", fresh, "--trials", trials, "--tlx", bad_tlx, expect=1)
        wanted = f"{bad_tlx}:3: column 'physical': must be a finite number in [1, 10] (got '11')"
        if wanted not in out.stderr:
            fail(f"stderr lacks '{wanted}':\n{out.stderr}")
        if counts(fresh) not in (None, (0, 0, 0)):
            fail(f"good trials with a bad questionnaire file were imported: {counts(fresh)}")
        say("a bad questionnaire row refuses the trials file too")

        # Refused by the database (all rows parse): a trial already there.
        before = counts(db)
        extra = write(p("extra.csv"), TRIALS_HEADER + "N03,novice,Manual,1,1,10,0,0,0,0,0,0\n"
                      + CANONICAL_TRIALS.splitlines(keepends=True)[4])
        out = run(study, "import", "--db", db, "--trials", extra, expect=1)
        if "participant 'N01' Humanoid official trial 1: already in the study" not in out.stderr:
            fail(f"a trial already in the study: stderr {out.stderr}")
        # A questionnaire of a participant in neither file nor study.
        orphan = write(p("orphan_tlx.csv"), TLX_HEADER + "X99,Manual,5,5,5,5,5\n")
        out = run(study, "import", "--db", db, "--trials", write(p("n4.csv"), TRIALS_HEADER +
                  "N04,novice,Manual,1,1,10,0,0,0,0,0,0\n"), "--tlx", orphan, expect=1)
        if "participant 'X99' Manual: the participant is not in the study" not in out.stderr:
            fail(f"an unknown participant's questionnaire: stderr {out.stderr}")
        if counts(db) != before:
            fail(f"refused imports changed the database: {before} -> {counts(db)}")
        say("the database refuses a trial it has and an unknown participant's questionnaire; "
            "nothing changes")

        # The schema's CHECKs refuse what the CSV rules refuse, even from sqlite3 directly.
        connection = sqlite3.connect(db)
        connection.execute("PRAGMA foreign_keys=ON")
        study_id, participant = connection.execute(
            "SELECT study, id FROM participants WHERE code = 'N01'").fetchone()
        insert = ("INSERT INTO trials(study, participant, platform, official, number, time_s,"
                  " failed_pickup, stretch_pegs, stretch_handoff, drop_ring, collision, straw)"
                  " VALUES(?, ?, ?, ?, ?, ?, 0, 0, 0, ?, 0, 0)")
        for label, values in (("time_s 0", ("Manual", 1, 7, 0.0, 0)),
                              ("platform 'manual'", ("manual", 1, 7, 1.0, 0)),
                              ("official 2", ("Manual", 2, 7, 1.0, 0)),
                              ("trial 0", ("Manual", 1, 0, 1.0, 0)),
                              ("drop -1", ("Manual", 1, 7, 1.0, -1)),
                              ("time_s inf", ("Manual", 1, 7, float("inf"), 0))):
            try:
                connection.execute(insert, (study_id, participant, *values))
                fail(f"the schema accepted a trial with {label}")
            except sqlite3.IntegrityError:
                pass
        try:
            connection.execute(insert, (study_id, 9999, "Manual", 1, 7, 1.0, 0))
            fail("the schema accepted a trial of a participant that does not exist")
        except sqlite3.IntegrityError:
            pass
        connection.rollback()
        version = connection.execute("PRAGMA user_version").fetchone()[0]
        connection.close()
        if version != 1:
            fail(f"user_version {version}, not 1")
        say("CHECK and FOREIGN KEY constraints refuse bad rows from another writer")

        # A newer schema is refused (exit 1, naming the file).
        newer = p("newer.sqlite")
        run(study, "import", "--db", newer, "--trials", trials, expect=0)
        connection = sqlite3.connect(newer)
        connection.execute("PRAGMA user_version=2")
        connection.commit()
        connection.close()
        out = run(study, "export", "--db", newer, "--trials", p("x.csv"), "--tlx", p("y.csv"),
                  expect=1)
        if f"study database {newer}: schema version 2 is newer than this build's 1" not in out.stderr:
            fail(f"a newer schema: stderr {out.stderr}")
        say("a newer schema version is refused")

        # Another program's SQLite file is not taken for a study database, nor changed.
        foreign = p("foreign.sqlite")
        connection = sqlite3.connect(foreign)
        connection.execute("CREATE TABLE notes(text TEXT)")
        connection.commit()
        connection.close()
        out = run(study, "import", "--db", foreign, "--trials", trials, expect=1)
        if f"study database {foreign}: not a study database" not in out.stderr:
            fail(f"another program's SQLite file: stderr {out.stderr}")
        connection = sqlite3.connect(foreign)
        tables = [name for (name,) in connection.execute("SELECT name FROM sqlite_master")]
        journal = connection.execute("PRAGMA journal_mode").fetchone()[0]
        connection.close()
        if tables != ["notes"] or journal != "delete":
            fail(f"another program's SQLite file was changed: tables {tables}, journal {journal}")
        say("another program's SQLite file is refused and left alone")

        # Exit codes and usage.
        if "usage: lapsurgie-study import" not in run(study, "--help", expect=0).stdout:
            fail("--help does not print the usage")
        for args in ([], ["frobnicate"], ["import", "--trials", trials],
                     ["import", "--db", db], ["export", "--db", db, "--trials", p("a.csv")],
                     ["report", "--db", db], ["report", "--db", db, "--format", "xml"],
                     ["import", "--db", db, "--trials", trials, "--bogus", "1"],
                     ["import", "--db", db, "--db", db, "--trials", trials],
                     ["import", "--db"]):
            out = run(study, *args, expect=2)
            if "usage:" not in out.stderr:
                fail(f"{args}: no usage on stderr")
        run(study, "import", "--db", p("none.sqlite"), "--trials", p("missing.csv"), expect=1)
        run(study, "export", "--db", p("missing.sqlite"), "--trials", p("a.csv"), "--tlx",
            p("b.csv"), expect=1)
        if os.path.exists(p("missing.sqlite")):
            fail("export created a database")
        out = run(study, "report", "--db", db, "--format", "json", "--study", "nope", expect=1)
        if "no study 'nope' (it has: peg-transfer)" not in out.stderr:
            fail(f"an unknown study: stderr {out.stderr}")
        say("exit codes: 0 done, 1 refused, 2 usage")

        # The report in its three formats (the figures are checked against SciPy elsewhere).
        report = json.loads(run(study, "report", "--db", db, "--format", "json", expect=0).stdout)
        for key in ("weights", "groups", "error_types", "tlx"):
            if key not in report:
                fail(f"the JSON report lacks '{key}': {sorted(report)}")
        if set(report["groups"]) != {"novice", "surgeon"}:
            fail(f"the JSON report's groups: {sorted(report['groups'])}")
        for fmt in ("markdown", "csv"):
            if not run(study, "report", "--db", db, "--format", fmt, expect=0).stdout.strip():
                fail(f"the {fmt} report is empty")
        say("report json|markdown|csv")
    print("OK", flush=True)


if __name__ == "__main__":
    main()
