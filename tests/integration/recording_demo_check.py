"""A headless demo recorded with --record DIR (docs/recording.md), read back
by an independent reader (Python's sqlite3 and a CDR decoder written for the
tests, rosbag2_reader.py): metadata.yaml is what `ros2 bag info` expects,
every message decodes, and the bag holds what the console logged (its
journal file, its report's cycle and command counts, the commands each
cycle's telemetry says it sent). Then `lapsurgie-replay --bag DIR` runs the
recorded cycles through the same build without a divergence, and with a
changed motion scale it diverges where the arms first move."""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

import rosbag2_reader
from dds_processes import fail

NAME = "recording_demo"
RUN_FOR_S = 30


def run_demo(console, workdir):
    bag = os.path.join(workdir, "demo-bag")
    journal = os.path.join(workdir, "journal.jsonl")
    report = os.path.join(workdir, "report.json")
    command = [console, "--headless", "--demo", "--quiet", "--run-for", str(RUN_FOR_S), "--record", bag,
               "--journal", journal, "--report", report]
    done = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=180)
    if done.returncode != 0:
        fail(NAME, f"the demo exited {done.returncode}: {done.stderr[-3000:]}")
    with open(report) as f:
        return bag, journal, json.load(f), done.stderr


def journal_lines(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def by_topic(bag):
    topics = {}
    for topic, _type, timestamp, message in bag.messages():
        topics.setdefault(topic, []).append((timestamp, message))
    return topics


def check_topics(topics, recording):
    expected = ["/lapsurgie/console/telemetry", "/lapsurgie/console/master_input", "/lapsurgie/console/journal",
                "/MTML/measured_cp", "/MTMR/measured_cp", "/MTML/gripper/measured_js",
                "/lapsurgie/left/servo_cp", "/lapsurgie/right/servo_cp", "/lapsurgie/left/jaw/servo_jp",
                "/lapsurgie/console/state", "/lapsurgie/left/measured_cp", "/lapsurgie/right/measured_cp",
                "/lapsurgie/robot/operating_state", "/lapsurgie/task/event", "/lapsurgie/console/video_frame"]
    for topic in expected:
        if not topics.get(topic):
            fail(NAME, f"no message on {topic}; recording.json says {json.dumps(recording)[:2000]}")


def check_telemetry(topics, report):
    cycles = [message for _t, message in topics["/lapsurgie/console/telemetry"]]
    numbers = [message["cycle"] for message in cycles]
    if numbers != list(range(numbers[0], numbers[0] + len(numbers))):
        fail(NAME, "the telemetry skips or repeats cycles")
    if numbers[0] != 0 or len(numbers) != report["loop"]["cycles"]:
        fail(NAME, f"telemetry holds cycles {numbers[0]}..{numbers[-1]}, the report says {report['loop']['cycles']}")
    engaged = [m for m in cycles if any(arm["state"] == 2 for arm in m["arms"])]
    if not engaged:
        fail(NAME, "no recorded cycle has an engaged arm")
    for message in cycles:
        for arm in message["arms"]:
            for key in ("theta1", "theta2", "insertion"):
                if not math.isfinite(arm[key]):
                    fail(NAME, f"cycle {message['cycle']}: {key} is not finite")
    return cycles


def check_commands(topics, cycles, report):
    """Each servo_cp on the wire is a command a cycle's telemetry says it sent."""
    for index, arm in enumerate(("left", "right")):
        wire = topics[f"/lapsurgie/{arm}/servo_cp"]
        published = report["arms"][arm]["published_commands"]
        # The recorder's reader sees the console's own writer in-process; a
        # best-effort sample may be lost under load, never invented.
        if len(wire) > published or len(wire) < 0.98 * published:
            fail(NAME, f"{arm}: {len(wire)} servo_cp in the bag, the report says {published} published")
        by_stamp = {}
        for message in cycles:
            telemetry = message["arms"][index]
            if telemetry["published"] and telemetry["fresh"]:
                by_stamp[telemetry["master_stamp_ns"]] = telemetry["command_wrist"]["position"]
        matched = 0
        for _t, message in wire:
            stamp = message["header"]["stamp"]["sec"] * 1_000_000_000 + message["header"]["stamp"]["nanosec"]
            if stamp in by_stamp:
                expected = by_stamp[stamp]
                got = message["pose"]["position"]
                if any(abs(expected[k] - got[k]) > 1e-12 for k in ("x", "y", "z")):
                    fail(NAME, f"{arm}: servo_cp at stamp {stamp} is {got}, its cycle's telemetry says {expected}")
                matched += 1
        if matched < 0.9 * len(by_stamp):
            fail(NAME, f"{arm}: only {matched} of {len(by_stamp)} fresh commands found on the wire by their stamp")


def check_journal(topics, journal_file, bag_dir):
    in_bag = [message for _t, message in topics["/lapsurgie/console/journal"]]
    session = journal_lines(journal_file)
    copy = journal_lines(os.path.join(bag_dir, "journal.jsonl"))
    if len(copy) != len(in_bag):
        fail(NAME, f"{len(in_bag)} journal messages in the bag, {len(copy)} lines in DIR/journal.jsonl")
    for line, message in zip(copy, in_bag):
        if line["name"] != message["name"] or line["message"] != message["message"] or line["kind"] != message["kind"]:
            fail(NAME, f"journal line {line} is {message} in the bag")
    wall = {line["wall_ns"] for line in session}
    if not all(line["wall_ns"] in wall for line in copy if not line.get("detail", {}).get("repeated_at_recording_start")):
        fail(NAME, "a journal line of the recording is not in the session journal")
    names = [line["name"] for line in copy]
    for name in ("config_in_use", "rcm_calibration", "recording_started", "recording_stopped"):
        if name not in names:
            fail(NAME, f"the bag's journal has no {name} line: {names[:40]}")


def check_video(topics, bag_dir):
    frames = [message for _t, message in topics["/lapsurgie/console/video_frame"]]
    files = {message["header"]["frame_id"] for message in frames}
    for name in files:
        path = os.path.join(bag_dir, name)
        if not os.path.exists(path) or os.path.getsize(path) == 0:
            fail(NAME, f"the video frames name {name}, which is not in the recording")
    pts = [message["pts_ns"] for message in frames]
    if any(b < a for a, b in zip(pts, pts[1:])):
        fail(NAME, "video frame times go backwards within a file")


def replay(replay_tool, bag_dir, workdir, cycles):
    done = subprocess.run([replay_tool, "--bag", bag_dir], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                          timeout=300)
    if done.returncode != 0:
        fail(NAME, f"lapsurgie-replay --bag exited {done.returncode} on the same build: {done.stdout[-2000:]} "
                   f"{done.stderr[-2000:]}")
    same = json.loads(done.stdout)
    if same["divergent_cycles"] != 0 or same["first_divergence"] is not None or same["cycles"] != len(cycles):
        fail(NAME, f"the same build diverges: {json.dumps(same)[:2000]}")
    # A different motion scale: the commands differ once an engaged arm moves.
    with open(os.path.join(bag_dir, "journal.jsonl")) as f:
        config_line = next(json.loads(line) for line in f if '"config_in_use"' in line)
    config = json.loads(config_line["detail"]["text"])
    config["scale"] = 0.5 * config["scale"] if config["scale"] > 0.1 else 2.0 * config["scale"]
    changed = os.path.join(workdir, "changed-scale.json")
    with open(changed, "w") as f:
        json.dump(config, f)
    done = subprocess.run([replay_tool, "--bag", bag_dir, "--config", changed], stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, text=True, timeout=300)
    if done.returncode != 1:
        fail(NAME, f"with another scale lapsurgie-replay exited {done.returncode}: {done.stdout[-2000:]} "
                   f"{done.stderr[-2000:]}")
    diverged = json.loads(done.stdout)["first_divergence"]
    first_moved = first_engaged_motion(cycles)
    if diverged is None or diverged["t"] != first_moved:
        fail(NAME, f"the changed scale diverged at {diverged}; an engaged arm's command first moved at {first_moved} s")
    return same, diverged, first_moved


def first_engaged_motion(cycles):
    """t of the first cycle whose command moved an arm that was engaged in it and the cycle before."""
    for before, now in zip(cycles, cycles[1:]):
        for a, b in zip(before["arms"], now["arms"]):
            if a["state"] == 2 and b["state"] == 2 and a["published"] and b["published"]:
                p, q = a["command_wrist"]["position"], b["command_wrist"]["position"]
                if any(abs(p[k] - q[k]) > 1e-9 for k in ("x", "y", "z")):
                    return now["t"]
    fail(NAME, "no engaged arm ever moved in the recording")


def review(console, bag_dir, cycles, frames):
    """--review DIR opens the bag in the review window (offscreen) and says what it holds."""
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
    shots = os.path.join(os.path.dirname(bag_dir), "shots")
    os.makedirs(shots, exist_ok=True)
    done = subprocess.run([console, "--review", bag_dir, "--quit-after", "3", "--screenshot", shots],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=120, env=env)
    if done.returncode != 0:
        fail(NAME, f"--review exited {done.returncode}: {done.stderr[-2000:]}")
    line = next((line for line in done.stdout.splitlines() if "review of" in line), "")
    if f" {len(cycles)} cycles" not in line or f" {frames} video frames" not in line:
        fail(NAME, f"--review says '{line}', the bag holds {len(cycles)} cycles and {frames} video frames")
    shown = next((line for line in done.stdout.splitlines() if "review shown at" in line), "")
    if "frame none" in shown or "cycle none" in shown or not os.path.exists(os.path.join(shots, "review.png")):
        fail(NAME, f"the review window at the recording's middle shows '{shown}'")
    return line


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--console", required=True)
    parser.add_argument("--replay", required=True)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="lapsurgie-recording-") as workdir:
        bag_dir, journal, report, _stderr = run_demo(args.console, workdir)
        info = rosbag2_reader.check_metadata(bag_dir)
        with open(os.path.join(bag_dir, "recording.json")) as f:
            recording = json.load(f)
        if recording.get("dropped", 0) != 0 or recording.get("stopped_reason"):
            fail(NAME, f"the recorder dropped or stopped: {json.dumps(recording)[:2000]}")
        bag = rosbag2_reader.open_bag(bag_dir)
        topics = by_topic(bag)
        check_topics(topics, recording)
        cycles = check_telemetry(topics, report)
        check_commands(topics, cycles, report)
        check_journal(topics, journal, bag_dir)
        check_video(topics, bag_dir)
        same, diverged, first_engaged = replay(args.replay, bag_dir, workdir, cycles)
        review(args.console, bag_dir, cycles, len(topics["/lapsurgie/console/video_frame"]))
        total = sum(len(v) for v in topics.values())
        print(f"{NAME}: PASS: {total} messages on {len(topics)} topics decoded, {len(cycles)} cycles, "
              f"metadata version {info['version']}, {info['message_count']} messages in {len(info['relative_file_paths'])} file(s); replay: {same['cycles']} cycles identical; a changed scale diverges at "
              f"{diverged['t']:.3f} s ({diverged['field']}), the cycle an engaged arm first moved")


if __name__ == "__main__":
    sys.exit(main())
