"""Processes of the soak: the console's children found in /proc, and the
figures sampled from /proc for each (RSS, open file descriptors, threads)."""
import os


def _stat_fields(pid):
    with open(f"/proc/{pid}/stat") as f:
        return f.read().rsplit(")", 1)[1].split()


def children_of(pid):
    """pid → comm of every process whose parent is `pid`."""
    found = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            if int(_stat_fields(entry)[1]) != pid:
                continue
            with open(f"/proc/{entry}/comm") as f:
                found[int(entry)] = f.read().strip()
        except (OSError, IndexError, ValueError):
            continue
    return found


def find_child(pid, comm_prefix):
    """The first child of `pid` whose comm starts with the prefix (comm is
    cut at 15 characters: lapsurgie-g1-bridge shows as lapsurgie-g1-br)."""
    for child, comm in sorted(children_of(pid).items()):
        if comm.startswith(comm_prefix[:15]):
            return child
    return None


def descendants_named(pid, comm_prefix, depth=3):
    """Like find_child but through a few generations (xvfb-run → console)."""
    frontier = [pid]
    for _ in range(depth):
        nxt = []
        for parent in frontier:
            for child, comm in children_of(parent).items():
                if comm.startswith(comm_prefix[:15]):
                    return child
                nxt.append(child)
        frontier = nxt
    return None


def sample(pid):
    """{'rss_kb', 'fds', 'threads', 'state'} of a running process, None if gone."""
    try:
        figures = {}
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                key, _, value = line.partition(":")
                if key == "VmRSS":
                    figures["rss_kb"] = int(value.split()[0])
                elif key == "Threads":
                    figures["threads"] = int(value)
                elif key == "State":
                    figures["state"] = value.split()[0]
        figures["fds"] = len(os.listdir(f"/proc/{pid}/fd"))
        if figures.get("state") == "Z":
            return None
        return figures
    except (OSError, ValueError):
        return None


def cpu_seconds(pid):
    """User + system CPU time of the process so far, s (None if gone)."""
    try:
        fields = _stat_fields(pid)
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    except (OSError, IndexError, ValueError):
        return None
