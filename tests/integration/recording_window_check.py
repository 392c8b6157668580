"""The window console's recording (docs/recording.md): `lapsurgie-console
--demo --record DIR` with a window (offscreen) records the session from its
first cycle, the video beside it from the window's own video feed; the bag
reads back with the independent reader, replays without a divergence on the
same build, and `--review DIR` shows a cycle and a frame of it."""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import rosbag2_reader
from dds_processes import fail

NAME = "recording_window"
RUN_FOR_S = 25


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--console", required=True)
    parser.add_argument("--replay", required=True)
    args = parser.parse_args()
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
    with tempfile.TemporaryDirectory(prefix="lapsurgie-recording-window-") as workdir:
        bag_dir = os.path.join(workdir, "window-bag")
        env["XDG_CONFIG_HOME"] = os.path.join(workdir, "config")  # no saved window state or settings
        env["XDG_DATA_HOME"] = os.path.join(workdir, "data")
        done = subprocess.run([args.console, "--demo", "--record", bag_dir, "--quit-after", str(RUN_FOR_S),
                               "--journal", os.path.join(workdir, "journal.jsonl")],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=180, env=env)
        if done.returncode != 0:
            fail(NAME, f"the window demo exited {done.returncode}: {done.stderr[-3000:]}")
        info = rosbag2_reader.check_metadata(bag_dir)
        with open(os.path.join(bag_dir, "recording.json")) as f:
            recording = json.load(f)
        per_topic = recording["per_topic"]
        if recording.get("stopped_reason") or recording.get("topics_not_recorded"):
            fail(NAME, f"the recording stopped or left topics out: {json.dumps(recording)[:2000]}")
        bag = rosbag2_reader.open_bag(bag_dir)
        cycles = [m for _topic, _type, _t, m in bag.messages("/lapsurgie/console/telemetry")]
        if not cycles or cycles[0]["cycle"] != 0:
            fail(NAME, "the window's recording does not start at the loop's first cycle")
        if not any(arm["state"] == 2 for m in cycles for arm in m["arms"]):
            fail(NAME, "no recorded cycle has an engaged arm")
        frames = per_topic.get("/lapsurgie/console/video_frame", 0)
        if frames == 0 or not recording.get("video_files"):
            fail(NAME, f"the window's video was not recorded: {json.dumps(recording)[:2000]}")
        for name in recording["video_files"]:
            if os.path.getsize(os.path.join(bag_dir, name)) == 0:
                fail(NAME, f"{name} is empty")
        replayed = subprocess.run([args.replay, "--bag", bag_dir], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                  text=True, timeout=300)
        report = json.loads(replayed.stdout) if replayed.stdout.strip() else {}
        if replayed.returncode != 0 or report.get("divergent_cycles") != 0:
            fail(NAME, f"the window's recording diverges on the same build ({replayed.returncode}): "
                       f"{replayed.stdout[-2000:]} {replayed.stderr[-2000:]}")
        shown = subprocess.run([args.console, "--review", bag_dir, "--quit-after", "3"], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True, timeout=120, env=env)
        line = next((line for line in shown.stdout.splitlines() if "review shown at" in line), "")
        if shown.returncode != 0 or not line or "frame none" in line or "cycle none" in line:
            fail(NAME, f"--review of the window's recording: exit {shown.returncode}, '{line}' {shown.stderr[-1000:]}")
        print(f"{NAME}: PASS: {info['message_count']} messages, {len(cycles)} cycles from cycle 0, {frames} video "
              f"frames in {recording['video_files']}; replay identical over {report['cycles']} cycles; {line.strip()}")


if __name__ == "__main__":
    sys.exit(main())
