"""Debian's cyclictest beside the console's loop: the same policy and
priority (SCHED_FIFO 80, core/include/lapsurgie/teleop/realtime.hpp), the
same period, memory locked as the console locks its own. Every wake-up's
latency is read live (-v) so that each 10 s period has its own figures, and
the whole run's histogram (-h, 1 µs bins) gives its p99."""
import subprocess
import threading
import time


def misses(latency_us, period_us):
    """Deadlines missed by one wake-up under the loop's rule
    (core/src/teleop/fixed_rate_loop.cpp): a cycle that ends after the next
    deadline misses every deadline it passed over. cyclictest does no work
    after waking, so its cycle ends at its wake-up."""
    return int(latency_us // period_us) if latency_us > period_us else 0


def percentile(sorted_values, p):
    """Nearest rank (as the console's periodic statistics)."""
    if not sorted_values:
        return None
    rank = max(1, min(len(sorted_values), int(-(-p * len(sorted_values) // 100))))
    return sorted_values[rank - 1]


def histogram_percentile(bins, overflows, p):
    """The p-th percentile (µs) of a 1 µs-bin histogram; overflows count as above the last bin."""
    total = sum(bins) + overflows
    if total == 0:
        return None
    need = -(-p * total // 100)
    seen = 0
    for value, count in enumerate(bins):
        seen += count
        if seen >= need:
            return value
    return len(bins)  # in the overflow


class Cyclictest:
    def __init__(self, period_us, priority, histogram_file, log_file, clock, max_us=20000, policy="fifo"):
        self.period_us = period_us
        self.histogram_file = histogram_file
        self.max_us = max_us
        self.clock = clock
        self.stall_us = 10 * period_us  # a wake-up this late is kept with its time: a machine stall
        self.stalls = []  # (soak s when read, µs)
        self.policy = policy
        self.command = ["cyclictest", "-m", "-p", str(priority), f"--policy={policy}", "-i", str(period_us), "-t", "1",
                        "-h", str(max_us), f"--histfile={histogram_file}", "-v", "-u"]
        self._log = open(log_file, "wb")
        self._lock = threading.Lock()
        self._window = []
        self.total = 0
        self.total_misses = 0
        self.max_us_seen = 0
        self.process = None
        self.reader = None

    def start(self):
        self.process = subprocess.Popen(self.command, stdout=subprocess.PIPE, stderr=self._log)
        self.reader = threading.Thread(target=self._read, daemon=True)
        self.reader.start()

    def _read(self):
        for raw in self.process.stdout:
            parts = raw.split(b":")
            if len(parts) != 3:
                continue
            try:
                value = int(parts[2])
            except ValueError:
                continue
            with self._lock:
                self._window.append(value)
                self.total += 1
                self.total_misses += misses(value, self.period_us)
                self.max_us_seen = max(self.max_us_seen, value)
                if value >= self.stall_us:
                    self.stalls.append((round(self.clock(), 3), value))

    def take_period(self):
        """The wake-ups since the last call: count, p99, max, missed deadlines."""
        with self._lock:
            values, self._window = self._window, []
        values.sort()
        return {"wakeups": len(values), "lateness_p99_us": percentile(values, 99),
                "lateness_max_us": values[-1] if values else None,
                "missed": sum(misses(v, self.period_us) for v in values)}

    def stop(self):
        """Ends it (SIGINT: it writes its histogram) and reads the histogram."""
        if self.process and self.process.poll() is None:
            self.process.send_signal(2)
            try:
                self.process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        if self.reader:
            self.reader.join(timeout=5)
        self._log.close()
        return self.read_histogram()

    def read_histogram(self):
        bins = [0] * self.max_us
        overflows = 0
        total = None
        try:
            with open(self.histogram_file) as f:
                for line in f:
                    if line.startswith("# Histogram Overflows:"):
                        overflows = int(line.split(":")[1].split()[0])
                    elif line.startswith("# Total:"):
                        total = int(line.split(":")[1].split()[0])
                    elif line[:1].isdigit():
                        value, count = line.split()[:2]
                        if int(value) < self.max_us:
                            bins[int(value)] = int(count)
        except OSError:
            return None
        return {"total": total, "overflows": overflows,
                "p50_us": histogram_percentile(bins, overflows, 50),
                "p99_us": histogram_percentile(bins, overflows, 99),
                "p99_9_us": histogram_percentile(bins, overflows, 99.9),
                "max_us": self.max_us_seen,
                "missed_deadlines": self.total_misses, "wakeups_read": self.total,
                "stalls": self.stalls, "stall_threshold_us": self.stall_us}


def granted():
    """Whether this process may use SCHED_FIFO (cyclictest then runs as the loop does)."""
    return subprocess.run(["chrt", "-f", "1", "true"], capture_output=True).returncode == 0


if __name__ == "__main__":  # a quick look: 5 s
    import tempfile, os
    d = tempfile.mkdtemp()
    c = Cyclictest(2000, 80, os.path.join(d, "h.txt"), os.path.join(d, "log"), time.monotonic)
    c.start()
    time.sleep(5)
    print(c.take_period(), c.stop())
