"""kill -9 during a recording (docs/recording.md): the headless demo records
with --record DIR and is killed (SIGKILL, no shutdown at all) once its
recording has run for a while. The bag must still open with the
independent reader (rosbag2_reader.py), its metadata.yaml must be
consistent with its files as of the last commit, and it must hold the
loop's telemetry up to at most 1 s before the kill; the journal file must
parse and hold its lines up to then too."""
import argparse
import json
import os
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time

import rosbag2_reader
from dds_processes import fail

NAME = "recording_kill"
CYCLES_BEFORE_KILL = 6000  # 12 s at 500 Hz: the demo has calibrated and engaged by then


def committed_cycles(bag_dir):
    """Telemetry rows committed so far in the first file (0 while it does not exist)."""
    path = os.path.join(bag_dir, os.path.basename(bag_dir) + "_0.db3")
    if not os.path.exists(path):
        return 0
    try:
        with sqlite3.connect(f"file:{path}?mode=ro", uri=True) as db:
            return db.execute("SELECT COUNT(*) FROM messages JOIN topics ON messages.topic_id = topics.id "
                              "WHERE topics.name = '/lapsurgie/console/telemetry'").fetchone()[0]
    except sqlite3.Error:
        return 0


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--console", required=True)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="lapsurgie-recording-kill-") as workdir:
        bag_dir = os.path.join(workdir, "bag")
        journal = os.path.join(workdir, "journal.jsonl")
        stderr = open(os.path.join(workdir, "console.stderr"), "wb")
        console = subprocess.Popen([args.console, "--headless", "--demo", "--quiet", "--record", bag_dir,
                                    "--journal", journal], stdout=subprocess.DEVNULL, stderr=stderr)
        deadline = time.monotonic() + 120
        while committed_cycles(bag_dir) < CYCLES_BEFORE_KILL:
            if console.poll() is not None:
                fail(NAME, f"the console exited {console.returncode} before the kill")
            if time.monotonic() > deadline:
                console.kill()
                fail(NAME, "the recording never held enough cycles")
            time.sleep(0.5)
        killed_wall_ns = time.time_ns()
        os.kill(console.pid, signal.SIGKILL)
        console.wait()
        stderr.close()

        info = rosbag2_reader.check_metadata(bag_dir, killed=True)
        bag = rosbag2_reader.open_bag(bag_dir)
        telemetry = [t for _topic, _type, t, _m in bag.messages("/lapsurgie/console/telemetry")]
        if not telemetry:
            fail(NAME, "no telemetry in the killed bag")
        behind_s = (killed_wall_ns - max(telemetry)) * 1e-9
        if behind_s > 1.0:
            fail(NAME, f"the killed bag ends {behind_s:.3f} s before the kill (at most 1 s)")
        engaged = sum(1 for _topic, _type, _t, m in bag.messages("/lapsurgie/console/telemetry")
                      if any(arm["state"] == 2 for arm in m["arms"]))
        if engaged == 0:
            fail(NAME, "the killed bag holds no engaged cycle")
        counts = {}
        for topic, _type, _t, _m in bag.messages():
            counts[topic] = counts.get(topic, 0) + 1
        with open(journal) as f:
            lines = f.read().split("\n")
        entries = [json.loads(line) for line in lines if line.strip()]
        names = [entry["name"] for entry in entries]
        for name in ("session_start", "config_in_use", "recording_started"):
            if name not in names:
                fail(NAME, f"the killed console's journal has no {name}: {names[:30]}")
        if "session_end" in names:
            fail(NAME, "a killed console cannot have written session_end")
        print(f"{NAME}: PASS: the bag killed with SIGKILL opens: {sum(counts.values())} messages on {len(counts)} "
              f"topics, telemetry up to {behind_s * 1000:.0f} ms before the kill; metadata version {info['version']}, {info['message_count']} messages in {len(info['relative_file_paths'])} file(s); "
              f"journal {len(entries)} lines")


if __name__ == "__main__":
    sys.exit(main())
