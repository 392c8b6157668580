"""Process helpers of the console ↔ simulator tests: start lapsurgie-sim,
the headless console and the CycloneDDS peer on a private DDS domain, stop
them cleanly (SIGINT) or kill them (SIGKILL, a crash), and read their JSON
reports. Waits poll files and processes; nothing here asserts timing."""
import atexit
import json
import os
import signal
import subprocess
import sys
import tempfile
import time


def fail(name, message):
    print(f"{name}: FAIL: {message}")
    sys.exit(1)


class Process:
    """A child process with its report file and captured stderr."""

    def __init__(self, label, command, report, workdir):
        self.label = label
        self.report = report
        self.stderr_path = os.path.join(workdir, f"{label}.stderr")
        self.stderr = open(self.stderr_path, "wb")
        self.process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=self.stderr)

    def stop(self, timeout=20.0):
        """SIGINT, then wait: the clean shutdown path (writes the report)."""
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGINT)
        return self.wait(timeout)

    def kill(self):
        """SIGKILL: a crash; no report is written."""
        if self.process.poll() is None:
            self.process.kill()
        self.process.wait()

    def wait(self, timeout=60.0):
        try:
            code = self.process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
            raise RuntimeError(f"{self.label} did not finish within {timeout} s")
        self.stderr.close()
        return code

    def log(self):
        with open(self.stderr_path, "rb") as f:
            return f.read().decode(errors="replace")

    def read_report(self):
        with open(self.report) as f:
            return json.load(f)


class Harness:
    """Programs of one test on one domain, in a private temporary folder."""

    def __init__(self, name, args):
        self.name = name
        self.args = args
        self.workdir = tempfile.mkdtemp(prefix=f"lapsurgie-{name}-")
        self.processes = []
        # fail() exits at once: whatever still runs of this test must not
        # outlive it and join the next test on the same domain (a simulator
        # left by an aborted run did, and moved the next run's tips).
        atexit.register(self.cleanup)

    def _start(self, label, command, with_report=True):
        report = os.path.join(self.workdir, f"{label}.json")
        if with_report:
            command = command + ["--report", report]
        process = Process(label, command, report, self.workdir)
        self.processes.append(process)
        return process

    def sim(self, label="sim", extra=()):
        return self._start(label, [self.args.sim, "--domain", str(self.args.domain), "--quiet", *extra])

    def console(self, master, label="console", run_for=None, extra=(), wrapper=()):
        """wrapper: a command the console runs under (prlimit, setpriv).
        Without a --video of its own the console shows none (--video none):
        lapsurgie-sim streams only when asked, and a console waiting for
        frames that never come holds every arm (video_lost)."""
        command = [*wrapper, self.args.console, "--headless", "--domain", str(self.args.domain), "--master", master,
                   "--calibration-dir", self.args.calibration_dir]
        if "--video" not in extra:
            command += ["--video", "none"]
        # The CycloneDDS peer plays dVRK without DDS-Security (it has none):
        # the console then runs plain DDS knowingly (docs/security.md).
        if master == "dvrk" and "--security" not in extra:
            command += ["--insecure"]
        if run_for is not None:
            command += ["--run-for", str(run_for)]
        return self._start(label, command + list(extra))

    def peer(self, scenario, label="peer", run_for=10.0, extra=()):
        command = [self.args.peer, "--domain", str(self.args.domain), "--scenario", scenario,
                   "--run-for", str(run_for), *extra]
        return self._start(label, command)

    def cleanup(self):
        for process in self.processes:
            if process.process.poll() is None:
                process.kill()

    def dump_logs(self):
        for process in self.processes:
            print(f"--- {process.label} stderr ---")
            print(process.log()[-4000:])


def wait_for_file(path, timeout=30.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if os.path.exists(path) and os.path.getsize(path) > 0:
            return True
        time.sleep(0.05)
    return False


def wait_for_log(process, text, timeout=30.0):
    """Polls the process's stderr for `text` (event lines)."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if text in process.log():
            return True
        if process.process.poll() is not None:
            return text in process.log()
        time.sleep(0.02)
    return False


def events(report, name=None, arm=None):
    return [e for e in report["events"]
            if (name is None or e["name"] == name) and (arm is None or e["arm"] == arm)]


def sim_stalled(sim_report):
    """Whether the simulator's own loop stopped for longer than its command
    timeout (this VM pauses a process for up to ~330 ms now and then): it
    then holds mid-motion and takes the next command as a resume, a jump
    that no console caused."""
    longest_cycle = sim_report["loop"]["compute_s"]["max"]
    return longest_cycle > sim_report["settings"]["command_timeout_s"]
