"""The soak's injected faults: a schedule, the log of what was injected
when, and the check that every fault the console reported was caused by
one of them. Times are the soak's monotonic clock, s since its start."""
import os
import signal
import time

# The console's fault-class events (docs/teleop.md "Fault table"): each must
# be explained by an injected fault. tip_speed_clamped and inverse_limited
# are the demo's own motion at the limits, counted but not faults.
FAULT_EVENTS = {
    "master_stale", "master_invalid_sample", "master_gripper_out_of_range", "master_jump", "robot_link_lost",
    "robot_fault", "robot_disabled", "video_lost", "tracking_error", "internal_error", "master_second_writer",
    "robot_not_ready", "inverse_unreachable", "inverse_invalid", "command_step_clamped",
}

# What each kind of fault may cause (and must cause, `expect`), and how long
# after it ends its consequences may still show (re-matching, the picture
# coming back, a tracking error as the arms catch up).
KINDS = {
    # The whole patient side frozen for longer than the link's 50 ms deadline:
    # no measured state, no video.
    "sim_sigstop": {"may": {"robot_link_lost", "video_lost", "tracking_error", "command_step_clamped",
                            "robot_not_ready", "master_stale"},
                    "expect": {"robot_link_lost"}, "grace_s": 3.0},
    # The G1 bridge frozen (with --robot g1): servo_cp unheard, measured state gone.
    "bridge_sigstop": {"may": {"robot_link_lost", "tracking_error", "command_step_clamped", "robot_not_ready",
                               "robot_fault", "robot_disabled"},
                       "expect": {"robot_link_lost"}, "grace_s": 4.0},
}


def schedule(total_s, first_s=45.0, every_s=60.0, g1=False):
    """(start s, kind, duration s) of each fault: from first_s on, one per
    every_s, taking turns between freezes of different lengths (and the
    bridge with --robot g1), none in the last 20 s (the run must end clean)."""
    plan = []
    kinds = [("sim_sigstop", 0.5), ("sim_sigstop", 2.0)] + ([("bridge_sigstop", 1.0)] if g1 else [])
    t = first_s
    k = 0
    while t + 20.0 <= total_s:
        kind, duration = kinds[k % len(kinds)]
        plan.append((t, kind, duration))
        t += every_s
        k += 1
    return plan


class Injector:
    """Runs the schedule: SIGSTOP, wait, SIGCONT, then the operator's
    acknowledge (SIGUSR1 to the headless console, --acknowledge-on-sigusr1)."""

    def __init__(self, clock, log):
        self.clock = clock
        self.log = log  # appended: dicts with t_s, kind, duration_s, pid, what
        self.injected = []

    def freeze(self, kind, pid, duration_s):
        if pid is None:
            self.log.append({"t_s": self.clock(), "kind": kind, "what": "skipped: no such process"})
            return
        start = self.clock()
        os.kill(pid, signal.SIGSTOP)
        time.sleep(duration_s)
        os.kill(pid, signal.SIGCONT)
        end = self.clock()
        entry = {"t_s": round(start, 3), "end_s": round(end, 3), "kind": kind, "pid": pid,
                 "duration_s": round(end - start, 3), "what": f"SIGSTOP pid {pid} for {duration_s} s, SIGCONT"}
        self.log.append(entry)
        self.injected.append(entry)
        return entry

    def acknowledge(self, console_pid, reason):
        os.kill(console_pid, signal.SIGUSR1)
        self.log.append({"t_s": round(self.clock(), 3), "kind": "acknowledge", "pid": console_pid,
                         "what": f"SIGUSR1 (operator acknowledge) {reason}"})


def journal_faults(path, wall_origin_s):
    """The fault events of a console's journal (docs/recording.md "Journal"),
    on the soak's clock: {t_s, arm, name, message}."""
    import json
    found = []
    try:
        with open(path) as f:
            for line in f:
                try:
                    entry = json.loads(line)
                except ValueError:
                    continue
                if entry.get("name") in FAULT_EVENTS and "wall_ns" in entry:
                    found.append({"t_s": round(entry["wall_ns"] * 1e-9 - wall_origin_s, 3),
                                  "arm": entry.get("arm", "both"), "name": entry["name"],
                                  "message": entry.get("message", "")})
    except OSError:
        pass
    return found


# A fault the machine caused: cyclictest, beside the loop, woke this late
# (≥ 10 periods) within this window of the fault (s before, s after).
STALL_WINDOW_S = (2.0, 1.0)


def explain(events, injected, stalls=()):
    """Splits the console's fault events into explained (inside an injected
    fault's window and of a kind it may cause), machine (not injected, but
    cyclictest saw a stall of ≥ 10 periods just before) and unexplained; and
    lists injected faults whose expected consequence never showed."""
    explained, machine, unexplained = [], [], []
    for event in events:
        if event["name"] not in FAULT_EVENTS:
            continue
        cause = None
        for entry in injected:
            kind = KINDS[entry["kind"]]
            if entry["t_s"] - 0.1 <= event["t_s"] <= entry["end_s"] + kind["grace_s"] and event["name"] in kind["may"]:
                cause = entry
                break
        stall = next(((t, us) for t, us in stalls
                      if t - STALL_WINDOW_S[1] <= event["t_s"] <= t + STALL_WINDOW_S[0]), None)
        if cause is None and stall is not None:
            machine.append(dict(event, stall_t_s=stall[0], stall_us=stall[1]))
        elif cause is None:
            unexplained.append(event)
        else:
            explained.append(dict(event, cause_t_s=cause["t_s"], cause=cause["kind"]))
    unseen = []
    for entry in injected:
        kind = KINDS[entry["kind"]]
        seen = {e["name"] for e in explained if e["cause_t_s"] == entry["t_s"]}
        if not kind["expect"] <= seen:
            unseen.append(dict(entry, missing=sorted(kind["expect"] - seen)))
    return explained, machine, unexplained, unseen
