"""One phase of the soak: a console (headless or its window under Xvfb)
with the demo, its children, and cyclictest beside it; sampled every
period until the phase's time is up."""
import json
import os
import re
import signal
import subprocess
import threading
import time

import soak_procs
from soak_cyclictest import Cyclictest

EVENT = re.compile(r"^lapsurgie-console:\s+(-?[\d.]+) s (\S+)\s+([a-z_]+): (.*)$")
STATS = "lapsurgie-console: stats "


class Phase:
    """Starts the console, reads its lines as they come (stamped with the
    soak's clock), samples /proc and cyclictest once per period."""

    def __init__(self, name, command, clock, work, args, window=False):
        self.name = name
        self.command = command
        self.clock = clock
        self.work = work
        self.args = args
        self.window = window
        self.samples = []
        self.events = []  # {t_s, arm, name, message}
        self.acknowledgements = []
        self.stats = []
        self._stats_ready = threading.Condition()
        self.console = None
        self.top = None
        self.start_s = None
        self.ordinary = None

    def _read_stdout(self, stream, log):
        for raw in stream:
            log.write(raw)
            line = raw.decode(errors="replace").rstrip("\n")
            if line.startswith(STATS):
                try:
                    figures = json.loads(line[len(STATS):])
                except ValueError:
                    continue
                figures["soak_t_s"] = self.clock()
                with self._stats_ready:
                    self.stats.append(figures)
                    self._stats_ready.notify_all()

    def _read_stderr(self, stream, log):
        for raw in stream:
            log.write(raw)
            log.flush()
            line = raw.decode(errors="replace").rstrip("\n")
            match = EVENT.match(line)
            if match:
                self.events.append({"t_s": round(self.clock(), 3), "console_t_s": float(match.group(1)),
                                    "arm": match.group(2), "name": match.group(3), "message": match.group(4)})
            elif "SIGUSR1: acknowledge" in line:
                self.acknowledgements.append(round(self.clock(), 3))

    def start(self):
        self.start_s = self.clock()
        out = open(os.path.join(self.work, f"{self.name}-console.stdout"), "wb")
        err = open(os.path.join(self.work, f"{self.name}-console.stderr"), "wb")
        self.top = subprocess.Popen(self.command, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                    start_new_session=True)
        threading.Thread(target=self._read_stdout, args=(self.top.stdout, out), daemon=True).start()
        threading.Thread(target=self._read_stderr, args=(self.top.stderr, err), daemon=True).start()
        self.console = self.top.pid if not self.window else None
        deadline = time.monotonic() + 30
        while self.console is None and time.monotonic() < deadline:  # xvfb-run → console
            self.console = soak_procs.descendants_named(self.top.pid, "lapsurgie-console")
            time.sleep(0.2)
        if self.console is None:
            raise RuntimeError(f"{self.name}: no lapsurgie-console under {self.command[0]}")

    def processes(self):
        """name → pid of every process of the phase now."""
        found = {"console": self.console}
        for name, prefix in (("sim", "lapsurgie-sim"), ("g1_bridge", "lapsurgie-g1-bridge")):
            pid = soak_procs.find_child(self.console, prefix)
            if pid:
                found[name] = pid
        if self.window:
            xvfb = soak_procs.descendants_named(self.top.pid, "Xvfb")
            if xvfb:
                found["xvfb"] = xvfb
        return found

    def wait_period(self, until_s):
        """Headless: the next stats line (the console's period); window: the soak's own period."""
        if self.window:
            time.sleep(max(0.0, min(self.args.period, until_s - self.clock())))
            return None
        with self._stats_ready:
            seen = len(self.stats)
            self._stats_ready.wait_for(lambda: len(self.stats) > seen or self.top.poll() is not None,
                                       timeout=max(0.1, min(self.args.period * 2, until_s - self.clock())))
            return self.stats[-1] if len(self.stats) > seen else None

    def sample(self, cyclictest, stats):
        row = {"t_s": round(self.clock(), 3), "phase": self.name, "processes": {},
               "cyclictest": cyclictest.take_period(), "cyclictest_other": self.ordinary.take_period(),
               "console": stats}
        for name, pid in self.processes().items():
            figures = soak_procs.sample(pid)
            if figures:
                figures["pid"] = pid
                row["processes"][name] = figures
        if cyclictest.process is not None:
            figures = soak_procs.sample(cyclictest.process.pid)
            if figures:
                row["processes"]["cyclictest"] = dict(figures, pid=cyclictest.process.pid)
        load = os.getloadavg()
        row["load_average"] = [round(v, 2) for v in load]
        self.samples.append(row)
        return row

    def stop(self, timeout=60):
        """Headless: SIGINT (it writes its report). The window quits by itself
        (--quit-after, just after the soak's time): waited for."""
        if self.top.poll() is None and not self.window:
            self.top.send_signal(signal.SIGINT)
        try:
            return self.top.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(self.top.pid, signal.SIGKILL)
            self.top.wait()
            return "killed after a time-out"


def run_phase(phase, seconds, injector_plan, injector, clock, work, args, on_sample):
    """Runs one phase for `seconds` with its cyclictest; the faults of
    `injector_plan` (phase-relative start s, kind, duration) on their own thread."""
    cyclictest = Cyclictest(2000 if args.rate == 500 else int(round(1e6 / args.rate)), args.priority,
                            os.path.join(work, f"{phase.name}-cyclictest-histogram.txt"),
                            os.path.join(work, f"{phase.name}-cyclictest.log"), clock)
    # The same timer at nice 0, SCHED_OTHER: what the ordinary threads (DDS
    # listeners, the video's) see of the machine; its stalls explain faults
    # that the real-time floor does not.
    ordinary = Cyclictest(cyclictest.period_us, 0, os.path.join(work, f"{phase.name}-cyclictest-other-histogram.txt"),
                          os.path.join(work, f"{phase.name}-cyclictest-other.log"), clock, policy="other")
    cyclictest.start()
    ordinary.start()
    phase.ordinary = ordinary
    phase.start()
    end_s = phase.start_s + seconds
    faults = threading.Thread(target=_inject, args=(phase, injector_plan, injector, clock, end_s), daemon=True)
    faults.start()
    while clock() < end_s and phase.top.poll() is None:
        stats = phase.wait_period(end_s)
        if phase.top.poll() is not None:
            break
        on_sample(phase.sample(cyclictest, stats))
    faults.join(timeout=10)
    code = phase.stop()
    histogram = cyclictest.stop()
    if histogram is not None:
        histogram["sched_other"] = ordinary.stop()
    return code, histogram


def _inject(phase, plan, injector, clock, end_s):
    for start, kind, duration in plan:
        at = phase.start_s + start
        while clock() < at:
            if phase.top.poll() is not None or clock() >= end_s:
                return
            time.sleep(min(0.2, at - clock()))
        target = "sim" if kind == "sim_sigstop" else "g1_bridge"
        pid = phase.processes().get(target)
        entry = injector.freeze(kind, pid, duration)
        if phase.window or entry is None:
            continue
        # The operator acknowledges once the cause has cleared, and again
        # until both arms have engaged again (the picture may come back after
        # the link), for at most 12 s.
        time.sleep(1.0)
        for attempt in range(8):
            if _engaged_again(phase.events, entry["end_s"]):
                break
            injector.acknowledge(phase.console, f"after {kind}" + (f", again ({attempt + 1})" if attempt else ""))
            time.sleep(1.5)


def _engaged_again(events, since_s):
    arms = {e["arm"] for e in list(events) if e["name"] == "engaged" and e["t_s"] > since_s}
    return {"left", "right"} <= arms
