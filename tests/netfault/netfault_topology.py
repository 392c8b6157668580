"""The network of the fault suite: a console namespace and a robot namespace
joined through a middle namespace that impairs what passes (README.md here).

    console ns            middle ns                      robot ns
    c0 10.8X.Y.1/24 ──veth── mc   [impairment]   mr ──veth── r0 10.8X.Y.2/24

The impairment is `tc netem` on mc and mr when the kernel has it, else
netfault_bridge (AF_PACKET frames from mc re-sent on mr and back, the same
parameters). Every name carries the driver's pid; close() removes all of it
and kills every process started in it (their process groups), also after a
failure. Each program runs with a private /dev/shm (a tmpfs in its own mount
namespace), so Fast DDS's shared-memory transport cannot join the two sides:
the only path is UDP over the veth addresses."""
import json
import os
import re
import signal
import subprocess
import time


def run(command, check=True):
    result = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if check and result.returncode != 0:
        raise RuntimeError(f"{' '.join(command)}: {result.stderr.strip() or result.returncode}")
    return result


def can_make_namespaces():
    """None when this process may build the topology, else why not."""
    if os.geteuid() != 0:
        return "not root: network namespaces need CAP_SYS_ADMIN and CAP_NET_ADMIN"
    name = f"lsnf-probe-{os.getpid()}"
    try:
        probe = run(["ip", "netns", "add", name], check=False)
    except FileNotFoundError:
        return "no `ip` program (iproute2) to make network namespaces"
    if probe.returncode != 0:
        return f"ip netns add failed: {probe.stderr.strip()}"
    run(["ip", "netns", "del", name], check=False)
    return None


def remove_stale():
    """Namespaces of an earlier driver that was killed before its cleanup
    (its pid is gone): removed, and returned."""
    removed = []
    for line in run(["ip", "netns", "list"], check=False).stdout.splitlines():
        match = re.match(r"(lsnf-[cmr]-(\d+))\b", line)
        if match and not os.path.exists(f"/proc/{match.group(2)}"):
            run(["ip", "netns", "del", match.group(1)], check=False)
            removed.append(match.group(1))
    return removed


def kernel_has_netem(middle_ns, device):
    """Tries a netem qdisc on a device of the middle namespace and removes it."""
    probe = run(["ip", "netns", "exec", middle_ns, "tc", "qdisc", "add", "dev", device, "root", "netem",
                 "delay", "0ms"], check=False)
    if probe.returncode != 0:
        return False, probe.stderr.strip()
    run(["ip", "netns", "exec", middle_ns, "tc", "qdisc", "del", "dev", device, "root"], check=False)
    return True, ""


class Topology:
    def __init__(self, subnet, bridge_program, seed, workdir, force_bridge=False):
        tag = os.getpid()
        self.console_ns, self.middle_ns, self.robot_ns = (f"lsnf-{k}-{tag}" for k in ("c", "m", "r"))
        self.console_ip, self.robot_ip = f"{subnet}.1", f"{subnet}.2"
        self.bridge_program = bridge_program
        self.seed = seed
        self.workdir = workdir
        self.force_bridge = force_bridge
        self.processes = []  # (label, Popen) started in a namespace
        self.bridge = None
        self.method = None
        self.why = ""

    # ------------------------------------------------------------ build / tear
    def open(self):
        for ns in (self.console_ns, self.middle_ns, self.robot_ns):
            run(["ip", "netns", "add", ns])
        for end, peer, ns, ip in (("c0", "mc", self.console_ns, self.console_ip),
                                  ("r0", "mr", self.robot_ns, self.robot_ip)):
            run(["ip", "link", "add", end, "netns", ns, "type", "veth", "peer", "name", peer,
                 "netns", self.middle_ns])
            self.ns(ns, ["ip", "addr", "add", f"{ip}/24", "dev", end])
            self.ns(ns, ["ip", "link", "set", end, "up"])
            self.ns(ns, ["ip", "link", "set", "lo", "up"])
            # Multicast (SPDP discovery, 239.255.0.1) leaves by the veth.
            self.ns(ns, ["ip", "route", "add", "224.0.0.0/4", "dev", end])
            self.ns(self.middle_ns, ["ip", "link", "set", peer, "up"])
        has_netem, why = kernel_has_netem(self.middle_ns, "mc")
        if has_netem and not self.force_bridge:
            self.method = "netem"
            # Frames still have to cross the middle: a kernel bridge there.
            self.ns(self.middle_ns, ["ip", "link", "add", "br0", "type", "bridge"])
            for dev in ("mc", "mr", "br0"):
                if dev != "br0":
                    self.ns(self.middle_ns, ["ip", "link", "set", dev, "master", "br0"])
                self.ns(self.middle_ns, ["ip", "link", "set", dev, "up"])
        else:
            self.method = "bridge"
            self.why = why if not has_netem else "netfault_bridge forced"
            stderr = open(os.path.join(self.workdir, "bridge.stderr"), "wb")
            self.bridge = subprocess.Popen(
                ["ip", "netns", "exec", self.middle_ns, "chrt", "-f", "50", self.bridge_program, "mc", "mr", str(self.seed)],
                stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=stderr, text=True, bufsize=1,
                start_new_session=True)
            if self.bridge.stdout.readline().strip() != "ready":
                raise RuntimeError("netfault_bridge did not start: see bridge.stderr")
        self.impair()
        return self

    def close(self):
        for _, process in self.processes:
            kill_group(process)
        if self.bridge is not None:
            kill_group(self.bridge)
        for ns in (self.console_ns, self.middle_ns, self.robot_ns):
            run(["ip", "netns", "del", ns], check=False)

    def leftovers(self):
        names = run(["ip", "netns", "list"], check=False).stdout
        return [ns for ns in (self.console_ns, self.middle_ns, self.robot_ns) if ns in names]

    # ------------------------------------------------------------- impairment
    def impair(self, loss=0.0, delay_ms=0.0, jitter_ms=0.0, reorder=0.0, reorder_gap_ms=10.0, partition=False):
        """The same impairment in both directions; all zero = a clean link."""
        if self.method == "bridge":
            self._command(f"set loss={loss} delay_ms={delay_ms} jitter_ms={jitter_ms} reorder={reorder} "
                          f"reorder_gap_ms={reorder_gap_ms} partition={int(partition)}")
            return
        for dev in ("mc", "mr"):
            args = ["delay", f"{delay_ms}ms"]
            if jitter_ms:
                args += [f"{jitter_ms}ms"]
            if reorder:
                # netem sends the reordered fraction at once, the rest delayed.
                args = ["delay", f"{max(delay_ms, reorder_gap_ms)}ms", "reorder", f"{reorder * 100}%"]
            args += ["loss", f"{100.0 if partition else loss * 100}%"]
            self.ns(self.middle_ns, ["tc", "qdisc", "replace", "dev", dev, "root", "netem", *args])

    def stats(self):
        if self.method != "bridge":
            return {}
        return json.loads(self._command("stats"))

    def _command(self, line):
        self.bridge.stdin.write(line + "\n")
        self.bridge.stdin.flush()
        answer = self.bridge.stdout.readline().strip()
        if answer.startswith("error") or not answer:
            raise RuntimeError(f"netfault_bridge refused '{line}': {answer}")
        return answer

    # -------------------------------------------------------------- processes
    def ns(self, ns, command):
        return run(["ip", "netns", "exec", ns, *command])

    def spawn(self, ns, label, command, stdout=subprocess.DEVNULL):
        """A program in a namespace, in its own process group, with a private
        /dev/shm (no shared-memory transport across namespaces)."""
        stderr = open(os.path.join(self.workdir, f"{label}.stderr"), "wb")
        wrapped = ["ip", "netns", "exec", ns, "sh", "-c",
                   'mount -t tmpfs -o size=512m lsnf-shm /dev/shm && exec "$0" "$@"', *command]
        process = subprocess.Popen(wrapped, stdout=stdout, stderr=stderr, start_new_session=True)
        self.processes.append((label, process))
        return process


def kill_group(process, grace=0.0):
    if process.poll() is None:
        try:
            os.killpg(process.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    try:
        process.wait(timeout=10)
    except subprocess.TimeoutExpired:
        pass


def stop_group(process, timeout):
    """SIGINT to the group (the programs write their reports), then SIGKILL."""
    if process.poll() is None:
        try:
            os.killpg(process.pid, signal.SIGINT)
        except ProcessLookupError:
            return process.poll()
    end = time.monotonic() + timeout
    while time.monotonic() < end and process.poll() is None:
        time.sleep(0.05)
    if process.poll() is None:
        kill_group(process)
    return process.returncode
