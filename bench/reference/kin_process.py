"""A `lapsurgie-kin` process driven one JSON line at a time (the benchmarks
compare_scipy.py and compare_g1_ik.py): the answer to each line is read
before the next is written, so `solve_ns` is the solve alone."""
import json
import queue
import subprocess
import threading

LINE_TIMEOUT_S = 10.0


class KinProcess:
    def __init__(self, cmd):
        self.proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     stderr=subprocess.PIPE, text=True, bufsize=1)
        self.lines = queue.Queue()
        threading.Thread(target=self._pump, daemon=True).start()

    def _pump(self):
        for line in self.proc.stdout:
            self.lines.put(line)
        self.lines.put(None)

    def ask(self, obj):
        self.proc.stdin.write(json.dumps(obj) + "\n")
        self.proc.stdin.flush()
        try:
            line = self.lines.get(timeout=LINE_TIMEOUT_S)
        except queue.Empty:
            raise RuntimeError("no answer within %.0f s: does lapsurgie-kin flush stdout after each line?"
                               % LINE_TIMEOUT_S)
        if line is None:
            raise RuntimeError("lapsurgie-kin exited early: " + self.proc.stderr.read()[-500:])
        return json.loads(line)

    def close(self):
        self.proc.stdin.close()
        rc = self.proc.wait(timeout=30)
        if rc != 0:
            raise RuntimeError("lapsurgie-kin exited with status %d" % rc)
