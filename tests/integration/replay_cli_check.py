#!/usr/bin/env python3
"""lapsurgie-replay as a program: reads a shipped recording, prints one JSON
line per arm per cycle, loads a configuration file, and refuses a bad one
naming the key and the rule."""
import argparse
import json
import os
import subprocess
import sys
import tempfile


def fail(message):
    print("replay_cli_check: FAIL:", message)
    sys.exit(1)


def run(replay, fixture, config=None):
    command = [replay] + (["--config", config] if config else [])
    with open(fixture, "rb") as stdin:
        return subprocess.run(command, stdin=stdin, capture_output=True, timeout=120)


def check_absurd_times(replay):
    """Absurd times answer "invalid" lines at once instead of stepping
    billions of cycles (the rule is in lapsurgie-replay --help)."""
    absurd = [1e20, "NaN", "Infinity", "1e400", -1.0, 5.0, 0.5, 200.0]
    lines = ['{"t": 1.0, "operator_present": true}']
    for t in absurd:
        lines.append('{"t": %s, "operator_present": true}' % (t if isinstance(t, str) else repr(t)))
    lines.append('{"t": 1.01, "operator_present": false}')
    text = ("\n".join(lines) + "\n").encode()
    result = subprocess.run([replay], input=text, capture_output=True, timeout=60)
    if result.returncode != 0:
        fail(f"absurd times: exit {result.returncode}: {result.stderr.decode()}")
    out = [json.loads(line) for line in result.stdout.decode().splitlines()]
    invalid = [line for line in out if line.get("status") == "invalid"]
    # 5.0 is a valid 4 s step; 0.5 is then earlier, 200 more than 60 s later, 1.01 earlier.
    expected_invalid = 8
    not_json = {3, 4, 5}  # NaN and Infinity are not JSON; nlohmann refuses 1e400 (overflow)
    if len(invalid) != expected_invalid or any("key 't'" not in line["error"]
                                               for line in invalid if line["line"] not in not_json):
        fail(f"absurd times: {len(invalid)} invalid lines, expected {expected_invalid}: {invalid}")
    cycles = (len(out) - len(invalid)) // 2
    if cycles > 3000:  # 1 s .. 5 s at 500 Hz, and nothing for the refused lines
        fail(f"absurd times: {cycles} cycles stepped")


def check_bag_refusals(replay):
    """--bag: a directory that is no recording, a missing argument and a bad
    configuration are exit 2 with the reason on stderr, nothing on stdout."""
    with tempfile.TemporaryDirectory() as folder:
        cases = [
            (["--bag", os.path.join(folder, "absent")], "absent"),
            (["--bag", folder], folder),
            (["--bag"], "--bag"),
            (["--bag", folder, "--config", os.path.join(folder, "absent.json")], "absent.json"),
        ]
        for arguments, named in cases:
            result = subprocess.run([replay] + arguments, capture_output=True, timeout=60)
            message = result.stderr.decode()
            if result.returncode != 2 or named not in message or result.stdout:
                fail(f"{arguments}: expected exit 2 naming {named!r} on stderr; got exit "
                     f"{result.returncode}: {message!r}, stdout {result.stdout[:200]!r}")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--replay", required=True)
    parser.add_argument("--fixtures", required=True)
    parser.add_argument("--config", required=True, help="the shipped default configuration file")
    args = parser.parse_args()
    fixture = os.path.join(args.fixtures, "engage_move_clutch.jsonl")

    result = run(args.replay, fixture)
    if result.returncode != 0:
        fail(f"exit {result.returncode}: {result.stderr.decode()}")
    lines = [json.loads(line) for line in result.stdout.decode().splitlines()]
    arms = [line["arm"] for line in lines]
    if arms[0::2] != ["left"] * (len(lines) // 2) or arms[1::2] != ["right"] * (len(lines) // 2):
        fail("expected one left and one right line per cycle, in that order")
    # 1.5 s of recording at the default 500 Hz.
    if not 740 <= len(lines) // 2 <= 760:
        fail(f"{len(lines) // 2} cycles for 1.5 s at 500 Hz")
    states = {line["state"] for line in lines if line["arm"] == "left"}
    if not {"ready", "engaged", "clutched"} <= states:
        fail(f"left arm states {sorted(states)}")

    same = run(args.replay, fixture, args.config)
    if same.stdout != result.stdout:
        fail("--config with the shipped file must give exactly the default's output")

    with open(args.config, encoding="utf-8") as source:
        config = json.load(source)
    config["limits"]["master_staleness_ms"] = 300
    with tempfile.TemporaryDirectory() as folder:
        bad = os.path.join(folder, "console.json")
        with open(bad, "w", encoding="utf-8") as out:
            json.dump(config, out)
        refused = run(args.replay, fixture, bad)
        message = refused.stderr.decode()
        if refused.returncode == 0 or "limits.master_staleness_ms" not in message or bad not in message:
            fail(f"a bad configuration must be refused naming file and key; got exit "
                 f"{refused.returncode}: {message!r}")
    check_absurd_times(args.replay)
    check_bag_refusals(args.replay)
    print(f"replay_cli_check: all checks passed ({len(lines) // 2} cycles)")


if __name__ == "__main__":
    main()
