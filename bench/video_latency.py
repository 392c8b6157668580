"""The video benchmark of issue 6: two 60 s runs of the console's display
path at 2 x 1280x720, 60 fps, under Xvfb with Mesa's OpenGL (the GL view:
YUV planes uploaded, converted in the fragment shader) and the HMD window
open.

1. replay: a pre-encoded, timestamp-striped H.264 stream sent over RTP at
   real time (bench_video_replay), received by `lapsurgie-console --demo
   --video rtp:PORT --hmd`: sustained fps, dropped frames, and the latency
   the console adds from a frame's first RTP packet to its presentation.
2. live: `lapsurgie-console --demo --hmd` with the simulator rendering and
   encoding the endoscope: the rate it sustains here, and glass-to-glass
   latency (render -> on screen).

Prints both with the machine's load (load average and CPU busy share over
the run, per process CPU) and writes the reports next to a summary JSON.
"""
import argparse
import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time


def cpu_times():
    with open("/proc/stat") as f:
        fields = [int(x) for x in f.readline().split()[1:]]
    idle = fields[3] + fields[4]
    return sum(fields), idle


def process_cpu_s(pid):
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        ticks = os.sysconf("SC_CLK_TCK")
        return (int(fields[11]) + int(fields[12]) + int(fields[13]) + int(fields[14])) / ticks
    except OSError:
        return None


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start_xvfb():
    for display in range(91, 120):
        if os.path.exists(f"/tmp/.X{display}-lock"):
            continue
        process = subprocess.Popen(["Xvfb", f":{display}", "-screen", "0", "1920x1080x24", "-nolisten", "tcp"],
                                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        for _ in range(100):
            if os.path.exists(f"/tmp/.X11-unix/X{display}"):
                return process, f":{display}"
            time.sleep(0.05)
        process.kill()
    sys.exit("video_latency: could not start Xvfb")


def run_console(console, extra, seconds, env, workdir, label, during=None):
    report = os.path.join(workdir, f"{label}.json")
    command = [console, "--demo", "--hmd", "--quit-after", str(seconds), "--report", report, *extra]
    busy0, idle0 = cpu_times()
    load0 = os.getloadavg()[0]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env, text=True)
    helper_cpu = None
    if during:
        helper_cpu = during()
    cpu = process_cpu_s(process.pid)
    out, err = process.communicate(timeout=seconds + 120)
    busy1, idle1 = cpu_times()
    if process.returncode != 0:
        sys.exit(f"video_latency: {label}: console exited {process.returncode}\n{err[-3000:]}")
    with open(report) as f:
        document = json.load(f)
    total = busy1 - busy0
    load = {"cpu_busy_share_of_machine": (total - (idle1 - idle0)) / total if total else 0.0,
            "loadavg_1min_start": load0, "loadavg_1min_end": os.getloadavg()[0],
            "console_cpu_s_until_quit": cpu, "sender_cpu_s": helper_cpu}
    return document, load, err


def describe(label, video, load, seconds):
    g2g, added = video["glass_to_glass"], video["console_added"]
    print(f"video_latency: {label}: received {video['received']}, presented {video['presented']}, dropped "
          f"{video['dropped']}, {video['presented'] / seconds:.1f} fps presented on average, "
          f"{video['fps_last_second']:.1f} fps in the last second")
    print(f"video_latency: {label}: console-added (first RTP packet -> on screen) p50 {added['p50_ms']:.2f} ms, "
          f"p99 {added['p99_ms']:.2f} ms, max {added['max_ms']:.2f} ms over {added['count']} frames")
    print(f"video_latency: {label}: glass-to-glass p50 {g2g['p50_ms']:.1f} ms, p99 {g2g['p99_ms']:.1f} ms, "
          f"max {g2g['max_ms']:.1f} ms over {g2g['count']} frames")
    print(f"video_latency: {label}: machine CPU busy {100 * load['cpu_busy_share_of_machine']:.0f} % of 2 cores, "
          f"load average {load['loadavg_1min_start']:.2f} -> {load['loadavg_1min_end']:.2f}")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--build", default="build/release")
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--out", default=None)
    args = parser.parse_args()
    console = os.path.join(args.build, "app/console/lapsurgie-console")
    replay = os.path.join(args.build, "bench/bench_video_replay")
    workdir = args.out or tempfile.mkdtemp(prefix="lapsurgie-video-bench-")
    os.makedirs(workdir, exist_ok=True)
    xvfb, display = start_xvfb()
    try:
        env = dict(os.environ, DISPLAY=display, QT_QPA_PLATFORM="xcb",
                   XDG_CONFIG_HOME=tempfile.mkdtemp(prefix="lapsurgie-xdg-"))
        stream = os.path.join(workdir, "striped.h264")
        subprocess.run([replay, "encode", stream, "--seconds", "10"], check=True)

        port = free_port()
        warmup = 4.0

        def send():
            time.sleep(warmup)
            sender = subprocess.Popen([replay, "send", stream, "--port", str(port), "--seconds", str(args.seconds)])
            sender.wait()
            return None

        replay_doc, replay_load, _ = run_console(console, ["--video", f"rtp:{port}"], args.seconds + warmup + 2,
                                                 env, workdir, "replay", during=send)
        live_doc, live_load, _ = run_console(console, [], args.seconds, env, workdir, "live")
    finally:
        xvfb.terminate()
        xvfb.wait()
    describe("replay", replay_doc["video"], replay_load, args.seconds)
    describe("live simulator", live_doc["video"], live_load, args.seconds)
    summary = {"replay": {"video": replay_doc["video"], "load": replay_load},
               "live": {"video": live_doc["video"], "load": live_load}}
    for run in summary.values():
        run["video"].pop("events", None)
    with open(os.path.join(workdir, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
    print(f"video_latency: reports in {workdir}")


if __name__ == "__main__":
    main()
