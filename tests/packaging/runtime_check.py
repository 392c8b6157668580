#!/usr/bin/python3
"""Integration test of the LapSurgie AppImage type-2 runtime.

Builds a small AppDir (in a directory whose name has spaces), packs it with
mksquashfs, appends it to the runtime and checks: the runtime's ELF form
(static, magic, reserved sections), its flags, extraction (full and by
pattern) against the source tree, extract-and-run (arguments, environment,
exit status, cleanup, signal forwarding), FUSE mode when this machine allows
a mount (else the fallback), and clear errors for a damaged payload.
"""
import argparse
import os
import random
import re
import shutil
import signal
import subprocess
import sys

from runtime_appdir import build_appdir, fuse_mounts, tree_manifest
from runtime_portable import check_portable

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "integration"))
from dds_processes import wait_for_file  # noqa: E402
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "packaging", "appimage"))
import elf_files  # noqa: E402

FAILURES = []
def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what, flush=True)
    if not condition:
        FAILURES.append(what)
    return condition


def run(args, **kw):
    kw.setdefault("capture_output", True)
    kw.setdefault("timeout", 60)
    return subprocess.run(args, text=True, errors="replace", **kw)


def parse_report(stdout):
    args = [line[4:] for line in stdout.splitlines() if line.startswith("ARG:")]
    env = {}
    for line in stdout.splitlines():
        key, sep, value = line.partition("=")
        if sep and key.isupper() and not line.startswith(("ARG:", "FD:")):
            env[key] = value
    fds = [line[3:] for line in stdout.splitlines() if line.startswith("FD:")]
    return args, env, fds


def kill_quietly(pid):
    try:
        os.kill(pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


def unmount_stale(workdir):
    """A runtime killed by a failed check can leave its FUSE mount behind."""
    with open("/proc/self/mountinfo") as f:
        for mountpoint in fuse_mounts(f.read()):
            if mountpoint.startswith(workdir + "/"):
                run(["umount", "-l", mountpoint])


def check_elf(runtime, appimage):
    interp = run(["readelf", "-lW", runtime]).stdout
    check("INTERP" not in interp and "Requesting program interpreter" not in interp,
          "runtime has no INTERP program header (static)")
    dynamic = run(["readelf", "-dW", runtime]).stdout
    check("NEEDED" not in dynamic, "runtime has no NEEDED entries")
    with open(runtime, "rb") as f:
        head = f.read(16)
    check(head[:4] == b"\x7fELF" and head[8:11] == b"AI\x02", "magic 'AI' 0x02 at offset 8")
    sections = elf_files.sections(runtime)
    with open(appimage, "rb") as f:
        blob = f.read(os.path.getsize(runtime))
    for name, size in ((".upd_info", 1024), (".sha256_sig", 1024), (".sig_key", 8192), (".digest_md5", 16)):
        offset, actual = sections.get(name, (0, -1))
        check(actual == size, f"section {name} is {size} bytes (found {actual})")
        check(actual > 0 and blob[offset:offset + actual] == bytes(actual),
              f"section {name} is all zero")
    return sections


def check_flags(runtime, appimage, sections, workdir):
    r = run([appimage, "--appimage-offset"])
    check(r.returncode == 0 and r.stdout == f"{os.path.getsize(runtime)}\n",
          f"--appimage-offset prints the runtime size {os.path.getsize(runtime)} "
          f"(got {r.stdout.strip()!r})")
    r = run([appimage, "--appimage-version"])
    check(re.fullmatch(r"LapSurgie AppImage runtime \S+ \(type 2; squashfuse [\d.]+, libfuse "
                       r"3\.\d+\)\n", r.stdout) is not None, f"--appimage-version: {r.stdout!r}")
    r = run([appimage, "--appimage-help"])
    flags = ["--appimage-extract", "--appimage-extract-and-run", "--appimage-mount",
             "--appimage-offset", "--appimage-updateinformation", "--appimage-updateinfo",
             "--appimage-signature", "--appimage-version", "--appimage-help"]
    check(r.returncode == 0 and all(f in r.stdout for f in flags), "--appimage-help lists all flags")
    r = run([appimage, "--appimage-bogus"])
    check(r.returncode == 1 and "--appimage-bogus" in r.stderr and "--appimage-extract" in r.stderr,
          "an unknown --appimage- flag fails with the list of flags")
    for flag in ("--appimage-updateinformation", "--appimage-updateinfo", "--appimage-signature"):
        r = run([appimage, flag])
        check(r.returncode == 0 and r.stdout == "\n", f"{flag} prints the empty reserved section")
    # Update information written into the file is read back by section name.
    edited = os.path.join(workdir, "edited.AppImage")
    shutil.copyfile(appimage, edited)
    os.chmod(edited, 0o755)
    info = b"gh-releases-zsync|lapsurgie|console|latest|*.zsync"
    with open(edited, "r+b") as f:
        f.seek(sections[".upd_info"][0])
        f.write(info)
    r = run([edited, "--appimage-updateinformation"])
    check(r.stdout == info.decode() + "\n", "--appimage-updateinformation reads .upd_info from the file")
    r = run([runtime, "--appimage-offset"], env=dict(os.environ, TARGET_APPIMAGE=edited))
    check(r.stdout == f"{os.path.getsize(runtime)}\n", "TARGET_APPIMAGE: offset of another AppImage")


def check_extract(appimage, appdir, workdir):
    source = tree_manifest(appdir)
    here = os.path.join(workdir, "extract here")
    os.makedirs(here)
    r = run([appimage, "--appimage-extract"], cwd=here)
    check(r.returncode == 0, f"--appimage-extract exits 0 (stderr: {r.stderr.strip()!r})")
    extracted = tree_manifest(os.path.join(here, "squashfs-root"))
    diff = sorted(set(source.items()) ^ set(extracted.items()))
    check(not diff, f"extracted tree equals the source ({len(source)} entries; differences: {diff[:5]})")
    listed = set(r.stdout.splitlines())
    check(listed == {"squashfs-root/" + p for p in source}, "--appimage-extract prints every path")
    for pattern, expected in (("usr/bin/*", {p for p in source if p.startswith("usr/bin/")}),
                              ("*.desktop", {"lapsurgie-test.desktop"}),
                              ("usr/lib", {p for p in source if p.startswith("usr/lib")})):
        shutil.rmtree(os.path.join(here, "squashfs-root"))
        r = run([appimage, "--appimage-extract", pattern], cwd=here)
        got = {p for p, v in tree_manifest(os.path.join(here, "squashfs-root")).items() if v[0] != "dir"}
        want = {p for p in expected if source[p][0] != "dir"}
        check(r.returncode == 0 and got == want and all(source[p] == tree_manifest(
            os.path.join(here, "squashfs-root"))[p] for p in got),
            f"--appimage-extract '{pattern}' extracts just {sorted(want)}, as in the source "
            f"(got {sorted(got)})")
        check(set(r.stdout.splitlines()) == {"squashfs-root/" + p for p in expected},
              f"--appimage-extract '{pattern}' prints only the matching paths")


def check_run(argv0, cwd, tmpdir, env_extra, extra_args, expect_appimage, label, mode="extract"):
    args = ["plain", "", "with spaces", "--appimage-offset", "ünï cödé"]
    env = dict(os.environ, TMPDIR=tmpdir, RT_EXIT_CODE="7", **env_extra)
    r = run([argv0] + extra_args + args, cwd=cwd, env=env)
    got_args, report, fds = parse_report(r.stdout)
    check(r.returncode == 7, f"{label}: AppRun's exit code 7 is returned (got {r.returncode}; "
                             f"stderr {r.stderr.strip()!r})")
    check(got_args == args, f"{label}: arguments passed verbatim ({got_args!r})")
    check(report.get("APPIMAGE") == expect_appimage, f"{label}: APPIMAGE={report.get('APPIMAGE')!r}")
    check(report.get("ARGV0") == argv0, f"{label}: ARGV0 is argv[0] as invoked ({report.get('ARGV0')!r})")
    check(report.get("OWD") == cwd, f"{label}: OWD is the caller's cwd ({report.get('OWD')!r})")
    prefix = "appimage_extracted_" if mode == "extract" else ".mount_"
    appdir = report.get("APPDIR", "")
    check(os.path.dirname(appdir) == tmpdir and os.path.basename(appdir).startswith(prefix),
          f"{label}: APPDIR is a private dir in $TMPDIR ({appdir!r})")
    if mode == "extract":
        check(report.get("APPDIR_MODE") == "700", f"{label}: APPDIR has mode 0700")
    check(report.get("TOOL_EXECUTABLE") == "yes", f"{label}: AppRun sees the executable tool")
    check("/dev/fuse" not in fds, f"{label}: AppRun did not inherit /dev/fuse")
    check(os.listdir(tmpdir) == [], f"{label}: the temporary directory is gone afterwards")
    return r, report


def check_sigterm(appimage, tmpdir, workdir, env_extra, label):
    ready, marker = os.path.join(workdir, "ready"), os.path.join(workdir, "marker")
    for p in (ready, marker):
        if os.path.exists(p):
            os.remove(p)
    env = dict(os.environ, TMPDIR=tmpdir, RT_WAIT_FOR_TERM="1", RT_READY=ready, RT_MARKER=marker,
               **env_extra)
    proc = subprocess.Popen([appimage], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            text=True)
    started = wait_for_file(ready, timeout=15.0)
    check(started, f"{label}: AppRun started and waits for SIGTERM")
    proc.send_signal(signal.SIGTERM)
    try:
        stderr = proc.communicate(timeout=15)[1]
    except subprocess.TimeoutExpired:  # the runtime hangs: clean up after it
        proc.kill()
        stderr = proc.communicate()[1]
        if started:
            for pid in open(ready).read().split():
                kill_quietly(int(pid))
        unmount_stale(workdir)
    leftovers = os.listdir(tmpdir)
    check(leftovers == [], f"{label}: the temporary directory is gone afterwards")
    for name in leftovers:  # keep later checks independent of this one
        shutil.rmtree(os.path.join(tmpdir, name), ignore_errors=True)
    check(os.path.exists(marker) and open(marker).read() == "got-term\n",
          f"{label}: SIGTERM to the runtime reached AppRun")
    check(proc.returncode == 42, f"{label}: runtime exits with AppRun's code 42 (got "
                                 f"{proc.returncode}; stderr {stderr.strip()!r})")


def check_fallback(command, env, caller, tmpdir, label):
    """A default run where FUSE cannot mount: one stderr line, then extraction."""
    r = run(command + ["probe"], cwd=caller, env=env)
    fuse_lines = [line for line in r.stderr.splitlines() if "FUSE" in line]
    check(len(fuse_lines) == 1 and "falling back to extract-and-run" in fuse_lines[0],
          f"{label}: one stderr line says FUSE is unavailable ({r.stderr.strip()!r})")
    check(r.returncode == 0 and "ARG:probe" in r.stdout and
          "/appimage_extracted_" in parse_report(r.stdout)[1].get("APPDIR", ""),
          f"{label}: AppRun ran from an extracted tree")
    check(os.listdir(tmpdir) == [], f"{label}: the temporary directory is gone afterwards")


def simulated_fuse_failures(appimage, env, caller, tmpdir):
    """As root, a private mount namespace can take FUSE away: no /dev at all,
    or /dev/fuse replaced by /dev/null (the mount itself then fails)."""
    probe = run(["unshare", "--mount", "--propagation", "private", "true"])
    if os.geteuid() != 0 or probe.returncode != 0:
        print("NOTE: cannot create a mount namespace here; simulated FUSE failures skipped",
              flush=True)
        return
    for label, setup in (("no /dev/fuse", "mount -t tmpfs tmpfs /dev"),
                         ("mount refused", "mount --bind /dev/null /dev/fuse")):
        wrapper = ["unshare", "--mount", "--propagation", "private", "sh", "-c",
                   setup + ' && exec "$0" "$@"', appimage]
        check_fallback(wrapper, env, caller, tmpdir, f"simulated fallback ({label})")


def check_fuse(appimage, appdir_src, tmpdir, workdir, caller):
    mountinfo_out = os.path.join(workdir, "mountinfo.txt")
    env = dict(os.environ, TMPDIR=tmpdir)
    env.pop("APPIMAGE_EXTRACT_AND_RUN", None)
    simulated_fuse_failures(appimage, env, caller, tmpdir)
    probe = run([appimage, "probe"], cwd=caller, env=env)
    if "FUSE is unavailable" in probe.stderr:
        print("NOTE: FUSE does not work on this machine; testing the extract-and-run fallback:\n"
              "      " + probe.stderr.strip(), flush=True)
        check_fallback([appimage], env, caller, tmpdir, "fallback")
        r = run([appimage, "--appimage-mount"], env=env)
        check(r.returncode == 1 and "cannot mount" in r.stderr, "--appimage-mount fails clearly")
        return "extract-and-run fallback (FUSE unavailable)"
    print("NOTE: FUSE mounts work on this machine; testing FUSE mode", flush=True)
    r, report = check_run(appimage, caller, tmpdir, {"RT_MOUNTINFO_OUT": mountinfo_out}, [],
                          os.path.realpath(appimage), "FUSE run", mode="fuse")
    mounts = fuse_mounts(open(mountinfo_out).read())
    appdir = report.get("APPDIR", "")
    check(mounts.get(appdir, "").startswith("fuse"),
          f"FUSE run: APPDIR {appdir!r} was a FUSE mount while AppRun ran ({mounts})")
    with open("/proc/self/mountinfo") as f:
        check(appdir not in fuse_mounts(f.read()) and not os.path.exists(appdir),
              "FUSE run: unmounted and mount point removed afterwards")
    check_sigterm(appimage, tmpdir, workdir, {}, "FUSE SIGTERM")
    # A background process left inside the mount must not keep the runtime alive.
    pid_file = os.path.join(workdir, "background.pid")
    try:  # the leftover sleeps 30 s: a runtime waiting for it would hang that long
        r = run([appimage], cwd=caller, env=dict(env, RT_EXIT_CODE="9", RT_BACKGROUND_PID=pid_file),
                timeout=20)
    except subprocess.TimeoutExpired as e:
        r = subprocess.CompletedProcess(e.cmd, "hung", "", str(e.stderr or ""))
        unmount_stale(workdir)
        for name in os.listdir(tmpdir):
            shutil.rmtree(os.path.join(tmpdir, name), ignore_errors=True)
    appdir = parse_report(r.stdout)[1].get("APPDIR", "")
    with open("/proc/self/mountinfo") as f:
        still_mounted = appdir in fuse_mounts(f.read())
    check(r.returncode == 9 and "still in use by background processes" in r.stderr and
          not still_mounted and not os.path.exists(appdir),
          f"FUSE run with a background process in APPDIR: exit 9, unmounted, removed "
          f"(rc {r.returncode}, stderr {r.stderr.strip()!r})")
    if os.path.exists(pid_file):
        kill_quietly(int(open(pid_file).read()))
    # --appimage-mount serves the image until SIGINT.
    proc = subprocess.Popen([appimage, "--appimage-mount"], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    mountpoint = proc.stdout.readline().rstrip("\n")
    ok = os.path.isdir(mountpoint)
    if ok:
        mounted = tree_manifest(mountpoint)
        source = tree_manifest(appdir_src)
        # FUSE shows the root-owned squashfs; compare contents, modes and links.
        ok = mounted == source
        check(ok, f"--appimage-mount: {mountpoint!r} shows the source tree "
                  f"(differences: {sorted(set(mounted.items()) ^ set(source.items()))[:5]})")
    else:
        check(False, f"--appimage-mount printed a mount point ({mountpoint!r})")
    proc.send_signal(signal.SIGINT)
    proc.wait(timeout=30)
    check(proc.returncode == 0 and not os.path.exists(mountpoint),
          f"--appimage-mount: SIGINT unmounts and removes the mount point (rc {proc.returncode})")
    return "FUSE mount"


def check_damaged(runtime, appimage, tmpdir, workdir):
    payload_size = os.path.getsize(appimage) - os.path.getsize(runtime)
    truncated = os.path.join(workdir, "truncated.AppImage")
    with open(appimage, "rb") as src, open(truncated, "wb") as dst:
        dst.write(src.read(os.path.getsize(runtime) + payload_size // 2))
    os.chmod(truncated, 0o755)
    env = dict(os.environ, TMPDIR=tmpdir)
    for label, extra, args in (("default run", {}, []),
                               ("extract-and-run", {"APPIMAGE_EXTRACT_AND_RUN": "1"}, []),
                               ("--appimage-extract", {}, ["--appimage-extract"])):
        r = run([truncated] + args, env=dict(env, **extra), cwd=workdir)
        check(r.returncode == 1 and truncated in r.stderr and "squashfs" in r.stderr
              and "ARG:" not in r.stdout,
              f"truncated payload, {label}: exit 1 with a clear error ({r.stderr.strip()!r})")
    check(os.listdir(tmpdir) == [], "truncated payload: no temporary directory left behind")
    shutil.rmtree(os.path.join(workdir, "squashfs-root"), ignore_errors=True)
    r = run([runtime], env=env)
    check(r.returncode == 1 and "no squashfs payload" in r.stderr and runtime in r.stderr,
          f"bare runtime: exit 1, 'no squashfs payload' ({r.stderr.strip()!r})")
    garbage = os.path.join(workdir, "garbage.AppImage")
    with open(runtime, "rb") as src, open(garbage, "wb") as dst:
        dst.write(src.read() + b"not a squashfs image at all")
    os.chmod(garbage, 0o755)
    r = run([garbage], env=env)
    check(r.returncode == 1 and 'expected magic "hsqs"' in r.stderr and
          str(os.path.getsize(runtime)) in r.stderr,
          f"garbage payload: exit 1 naming the magic and offset ({r.stderr.strip()!r})")


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--runtime", required=True)
    parser.add_argument("--workdir", required=True)
    parser.add_argument("--seed", type=int, default=None)
    opts = parser.parse_args()
    seed = opts.seed if opts.seed is not None else random.SystemRandom().randrange(2**32)
    print(f"random seed: {seed} (rerun with --seed {seed})", flush=True)

    opts.runtime = os.path.abspath(opts.runtime)
    workdir = os.path.abspath(opts.workdir)
    unmount_stale(workdir)
    shutil.rmtree(workdir, ignore_errors=True)
    base = os.path.join(workdir, "Test App dir")
    appdir = os.path.join(base, "App Dir")
    build_appdir(appdir, seed)
    squashfs = os.path.join(base, "payload.squashfs")
    r = run(["mksquashfs", appdir, squashfs, "-comp", "zstd", "-root-owned", "-noappend",
             "-no-progress", "-quiet"])
    if r.returncode != 0:
        sys.exit(f"mksquashfs failed: {r.stderr}")
    appimage = os.path.join(base, "Test App-x86_64.AppImage")
    with open(appimage, "wb") as out:
        for part in (opts.runtime, squashfs):
            with open(part, "rb") as f:
                shutil.copyfileobj(f, out)
    os.chmod(appimage, 0o755)
    tmpdir = os.path.join(workdir, "tmp dir")
    caller = os.path.join(workdir, "caller cwd")
    bindir = os.path.join(workdir, "bin dir")
    for d in (tmpdir, caller, bindir):
        os.makedirs(d)
    link = os.path.join(bindir, "lapsurgie-sim")
    os.symlink(appimage, link)

    sections = check_elf(opts.runtime, appimage)
    check_flags(opts.runtime, appimage, sections, workdir)
    check_extract(appimage, appdir, workdir)
    relative = os.path.relpath(appimage, caller)
    check_run(relative, caller, tmpdir, {"APPIMAGE_EXTRACT_AND_RUN": "1"}, [], appimage,
              "APPIMAGE_EXTRACT_AND_RUN=1")
    check_run(appimage, caller, tmpdir, {}, ["--appimage-extract-and-run"], appimage,
              "--appimage-extract-and-run")
    check_run(link, caller, tmpdir, {"APPIMAGE_EXTRACT_AND_RUN": "1"}, [], appimage,
              "symlink lapsurgie-sim")
    check_run(opts.runtime, caller, tmpdir, {"APPIMAGE_EXTRACT_AND_RUN": "1",
                                             "TARGET_APPIMAGE": appimage}, [], appimage,
              "TARGET_APPIMAGE")
    check_sigterm(appimage, tmpdir, workdir, {"APPIMAGE_EXTRACT_AND_RUN": "1"}, "extract SIGTERM")
    check_portable(appimage, link, tmpdir, check, run, parse_report)
    mode = check_fuse(appimage, appdir, tmpdir, workdir, caller)
    check_damaged(opts.runtime, appimage, tmpdir, workdir)

    print(f"\nmode tested for a default run: {mode}")
    if FAILURES:
        print(f"{len(FAILURES)} check(s) failed:\n  " + "\n  ".join(FAILURES))
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
