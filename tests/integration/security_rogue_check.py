#!/usr/bin/env python3
"""An unauthenticated participant gets nothing in and nothing out of a
secured robot link (docs/security.md), and the same participant does get
through to a plain one, so the secured result is not vacuous.

The rogue is lapsurgie-cyclone-peer --rogue (Cyclone DDS, no DDS-Security):
it writes servo_cp and jaw/servo_jp (a pose far from the neutral one, jaw
0.9 rad), forges measured_cp and operating_state, and reads every topic the
console and the robot publish; its report counts matches and samples.

  secured   lapsurgie-pki init KS; lapsurgie-sim --security KS, the headless
            console --security KS (a script that holds still, never engaged)
            and the rogue, on --domain. The rogue matches no reader and no
            writer and receives nothing; the simulator receives no servo_cp
            or jaw command (the console sent none) and its arms never move;
            the console hears the secured simulator (the pair itself talks).
  plain     the same three without --security (console --insecure), on
            --domain + 1: the rogue's writers match the simulator's readers,
            its readers match and receive the console's and the robot's
            topics, and its servo_cp reaches the simulator's reader (there
            the single-writer gate drops it: the console owns the topic).
  no console  plain simulator and rogue alone, on --domain + 2: the
            simulator follows the rogue (servo_cp received, jaw at 0.9 rad,
            arms moved): the rogue's commands are ones the robot would obey.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import types

import dds_processes as dp

NAME = "security_rogue_check"
ROGUE_JAW = 0.9
RUN_FOR = 5.0  # the rogue's writing time per phase
HOLD_SCRIPT = "\n".join(json.dumps(line) for line in [
    {"t": 0.0, "operator_present": True},
    {"t": 0.0, "arm": "left", "pose": {"p": [0.0, 0.0, 0.0], "q": [0.0, 0.0, 0.0, 1.0]}, "gripper": 0.0},
    {"t": 0.0, "arm": "right", "pose": {"p": [0.0, 0.0, 0.0], "q": [0.0, 0.0, 0.0, 1.0]}, "gripper": 0.0},
    {"t": 60.0, "arm": "left", "pose": {"p": [0.0, 0.0, 0.0], "q": [0.0, 0.0, 0.0, 1.0]}, "gripper": 0.0},
    {"t": 60.0, "arm": "right", "pose": {"p": [0.0, 0.0, 0.0], "q": [0.0, 0.0, 0.0, 1.0]}, "gripper": 0.0},
]) + "\n"


class Failures:
    def __init__(self, phase):
        self.phase = phase
        self.messages = []

    def check(self, ok, message):
        if not ok:
            self.messages.append(f"[{self.phase}] {message}")
        return ok


def moved(arm):
    """Whether a simulated arm's chain coordinates ever changed."""
    for key in ("theta1_range_rad", "theta2_range_rad", "insertion_range_m"):
        r = arm[key]
        if r is not None and r[1] - r[0] > 1e-6:
            return True
    return abs(arm["final_jaw_rad"] - ROGUE_JAW) < 0.05


def run_phase(label, args, domain, workdir, keystore=None, with_console=True):
    """Starts the simulator, the console (optional) and the rogue; returns their reports."""
    ns = types.SimpleNamespace(sim=args.sim, console=args.console, peer=args.peer, domain=domain,
                               calibration_dir=os.path.join(workdir, "calibration"))
    os.makedirs(ns.calibration_dir, exist_ok=True)
    harness = dp.Harness(f"{NAME}-{label}", ns)
    security = ["--security", keystore] if keystore else []
    try:
        sim = harness.sim(extra=["--loopback-only", *security])
        console = None
        if with_console:
            script = os.path.join(workdir, "hold.jsonl")
            with open(script, "w") as f:
                f.write(HOLD_SCRIPT)
            console = harness.console(f"script:{script}", run_for=RUN_FOR + 3.0,
                                      extra=["--no-auto-engage", "--quiet", *(security or ["--insecure"])])
        time.sleep(1.0)  # the secured pair authenticates meanwhile
        rogue = harness._start("rogue", [args.peer, "--rogue", "--domain", str(domain), "--run-for", str(RUN_FOR)])
        if rogue.wait(timeout=30) != 0:
            raise RuntimeError("the rogue failed:\n" + rogue.log())
        if console is not None and console.wait(timeout=30) != 0:
            raise RuntimeError("the console failed:\n" + console.log())
        if sim.stop() != 0:
            raise RuntimeError("the simulator failed:\n" + sim.log())
        return (sim.read_report(), console.read_report() if console else None, rogue.read_report())
    except Exception as error:
        harness.dump_logs()
        harness.cleanup()
        dp.fail(NAME, f"{label}: {error}")


def topic_short(name):
    return name.removeprefix("rt/lapsurgie/")


def check_secured(sim, console, rogue):
    f = Failures("secured")
    totals = rogue["totals"]
    f.check(totals["written"] > 0 and totals["write_errors"] == 0,
            f"the rogue did not write (written {totals['written']}, errors {totals['write_errors']})")
    for t in rogue["topics"]:
        name = topic_short(t["topic"])
        if t["forged"]:
            f.check(t["total_matched_readers"] == 0,
                    f"LEAK: the rogue's {name} writer matched {t['total_matched_readers']} reader(s) "
                    f"{t['reader_type_names']}")
        f.check(t["total_matched_writers"] == 0,
                f"LEAK: the rogue's {name} reader matched {t['total_matched_writers']} writer(s)")
        f.check(t["received"] == 0, f"LEAK: the rogue received {t['received']} sample(s) of {name}")
    link = sim["link"]
    published = console["dds"]["servo_published"]
    f.check(link["servo_cp_received"] == published,
            f"LEAK: the simulator received {link['servo_cp_received']} servo_cp, the console published {published}")
    f.check(link["second_writers_refused"] == 0 and link["second_writer_samples_dropped"] == 0,
            f"LEAK: the simulator saw a second commanding writer ({link['second_writers_refused']} refused, "
            f"{link['second_writer_samples_dropped']} samples dropped)")
    f.check(link["messages_rejected"] == 0, f"the simulator rejected {link['messages_rejected']} message(s)")
    for arm_name, arm in sim["arms"].items():
        f.check(arm["jaw_commands_received"] == 0,
                f"LEAK: the simulator's {arm_name} arm received {arm['jaw_commands_received']} jaw/servo_jp")
        if published == 0:
            f.check(arm["commands_received"] == 0,
                    f"LEAK: the simulator's {arm_name} arm received {arm['commands_received']} servo_cp")
            f.check(not moved(arm), f"LEAK: the simulator's {arm_name} arm moved (jaw {arm['final_jaw_rad']}, "
                                    f"theta1 {arm['theta1_range_rad']}, insertion {arm['insertion_range_m']})")
    dds = console["dds"]
    # Positive control: the secured console and simulator talk to each other.
    f.check(dds["measured_received"] > 0 and dds["operating_state_received"] > 0,
            f"no live secured link: the console received {dds['measured_received']} measured samples and "
            f"{dds['operating_state_received']} operating states from the secured simulator")
    f.check(dds["matched_measured_writers"] <= 2,
            f"LEAK: the console matched {dds['matched_measured_writers']} measured_cp writers (the simulator has 2)")
    f.check(dds["measured_rejected"] == 0 and dds["joint_states_rejected"] == 0 and not dds["rejected"],
            f"the console rejected samples: {dds['measured_rejected']} measured, "
            f"{dds['joint_states_rejected']} joint states, {dds['rejected']}")
    return f.messages


def check_plain(sim, console, rogue):
    f = Failures("plain")
    by_topic = {topic_short(t["topic"]): t for t in rogue["topics"]}
    for name in ("left/servo_cp", "right/servo_cp", "left/jaw/servo_jp", "right/jaw/servo_jp"):
        f.check(by_topic[name]["total_matched_readers"] > 0,
                f"control failed: the rogue's {name} writer matched no reader on plain DDS")
    for name in ("left/measured_cp", "robot/operating_state"):
        f.check(by_topic[name]["total_matched_readers"] > 0,
                f"control failed: the rogue's forged {name} matched no reader (the console's) on plain DDS")
    for name in ("left/measured_cp", "right/measured_js", "robot/operating_state", "console/state"):
        t = by_topic[name]
        f.check(t["total_matched_writers"] > 0 and t["received"] > 0,
                f"control failed: the rogue's {name} reader matched {t['total_matched_writers']} writers, "
                f"received {t['received']}")
    link = sim["link"]
    reached = link["servo_cp_received"] + link["second_writer_samples_dropped"]
    f.check(reached > 0, "control failed: none of the rogue's servo_cp reached the plain simulator")
    return f.messages


def check_no_console(sim, rogue):
    f = Failures("no console")
    f.check(sim["link"]["servo_cp_received"] > 0, "control failed: the plain simulator received no servo_cp")
    for arm_name, arm in sim["arms"].items():
        f.check(arm["commands_received"] > 0 and arm["jaw_commands_received"] > 0,
                f"control failed: the {arm_name} arm received {arm['commands_received']} servo_cp, "
                f"{arm['jaw_commands_received']} jaw commands")
        f.check(moved(arm) and abs(arm["final_jaw_rad"] - ROGUE_JAW) < 0.05,
                f"control failed: the {arm_name} arm did not follow the rogue (jaw {arm['final_jaw_rad']})")
    return f.messages


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--sim", required=True)
    parser.add_argument("--console", required=True)
    parser.add_argument("--peer", required=True, help="lapsurgie-cyclone-peer")
    parser.add_argument("--pki", required=True, help="lapsurgie-pki")
    parser.add_argument("--domain", type=int, required=True, help="the secured phase's; the plain ones use +1, +2")
    args = parser.parse_args()
    start = time.monotonic()
    workdir = tempfile.mkdtemp(prefix=f"lapsurgie-{NAME}-")
    keystore = os.path.join(workdir, "keystore")
    made = subprocess.run([args.pki, "init", keystore], capture_output=True, text=True)
    if made.returncode != 0:
        dp.fail(NAME, f"lapsurgie-pki init failed: {made.stderr}")

    s_sim, s_console, s_rogue = run_phase("secured", args, args.domain, workdir, keystore=keystore)
    p_sim, p_console, p_rogue = run_phase("plain", args, args.domain + 1, workdir)
    n_sim, _, n_rogue = run_phase("no-console", args, args.domain + 2, workdir, with_console=False)

    def line(phase, sim, console, rogue):
        t = rogue["totals"]
        text = (f"{NAME}: {phase:10s} rogue: wrote {t['written']}, matched {t['matched_readers']} readers / "
                f"{t['matched_writers']} writers, received {t['received']}, saw {rogue['participants_discovered']} "
                f"participants; sim: servo_cp received {sim['link']['servo_cp_received']}, "
                f"second-writer dropped {sim['link']['second_writer_samples_dropped']}, jaw "
                f"{sim['arms']['left']['final_jaw_rad']:.2f}")
        if console is not None:
            d = console["dds"]
            text += (f"; console: measured {d['measured_received']}, operating_state "
                     f"{d['operating_state_received']}, measured writers {d['matched_measured_writers']}")
        print(text)

    line("secured", s_sim, s_console, s_rogue)
    line("plain", p_sim, p_console, p_rogue)
    line("no console", n_sim, None, n_rogue)
    failures = check_secured(s_sim, s_console, s_rogue) + check_plain(p_sim, p_console, p_rogue) + \
        check_no_console(n_sim, n_rogue)
    if failures:
        print(f"{NAME}: FAIL ({len(failures)}):")
        for message in failures:
            print(f"  {message}")
        sys.exit(1)
    shutil.rmtree(workdir, ignore_errors=True)  # the keystore's private keys
    print(f"{NAME}: PASS in {time.monotonic() - start:.1f} s")


if __name__ == "__main__":
    main()
