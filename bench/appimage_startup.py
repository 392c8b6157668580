"""How long the AppImage takes to start: `--version` through a FUSE mount and
through extract-and-run (APPIMAGE_EXTRACT_AND_RUN=1), each repeated, under a
cleared environment. Prints median, p90 and max per mode; nothing is asserted.

  /usr/bin/python3 bench/appimage_startup.py build/appimage/LapSurgie_Console-0.1.0-x86_64.AppImage --runs 15"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time


def percentile(values, fraction):
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(round(fraction * (len(ordered) - 1))))]


def timed_runs(appimage, env, runs):
    times = []
    for _ in range(runs):
        started = time.monotonic()
        result = subprocess.run([appimage, "--version"], capture_output=True, text=True, env=env, timeout=300)
        times.append(time.monotonic() - started)
        if result.returncode != 0:
            sys.exit(f"{appimage} --version exited {result.returncode}: {result.stderr[-2000:]}")
        if "falling back to extract-and-run" in result.stderr and "APPIMAGE_EXTRACT_AND_RUN" not in env:
            print("note: FUSE mount refused on this machine, the 'fuse' figures are extractions")
    return times


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("appimage")
    parser.add_argument("--runs", type=int, default=15)
    args = parser.parse_args()
    appimage = os.path.abspath(args.appimage)
    home = tempfile.mkdtemp(prefix="appimage-bench-home-")
    env = {"HOME": home, "PATH": "/usr/bin:/bin", "LANG": "C.UTF-8", "QT_QPA_PLATFORM": "offscreen"}
    print(f"{os.path.basename(appimage)}: {os.path.getsize(appimage) / 1e6:.1f} MB, {args.runs} runs per mode")
    for mode, extra in (("fuse", {}), ("extract-and-run", {"APPIMAGE_EXTRACT_AND_RUN": "1"})):
        times = timed_runs(appimage, dict(env, **extra), args.runs)
        print(f"{mode:>16}: median {statistics.median(times) * 1e3:7.0f} ms, p90 {percentile(times, 0.9) * 1e3:7.0f} ms, "
              f"max {max(times) * 1e3:7.0f} ms")


if __name__ == "__main__":
    main()
