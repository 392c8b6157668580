"""The AppImage smoke test (issue 8): builds LapSurgie_Console-<version>-x86_64.AppImage
from this build directory with packaging/appimage/make_appimage.py, then checks

  1. the format: ELF with 'AI\\x02' at offset 8, the squashfs right after the
     ELF image (and --appimage-offset says so), .upd_info / .sha256_sig /
     .sig_key present, the type-2 MD5 digest in .digest_md5;
  2. its content: AppRun, the desktop file, a 256x256 icon and .DirIcon, valid
     metadata; every bundled ELF resolves inside the AppDir or the exclude list;
     every GStreamer element the pipelines use is in the bundled plugins;
  3. that it runs extract-and-run under a cleared environment (only what a
     desktop session has, QT_QPA_PLATFORM=offscreen): --version, the tools
     through a subcommand and an argv[0] link, and the headless demo with its
     report checked while every shared object its processes map is watched;
  4. the window demo on an X server (Xvfb, xcb, the OpenGL view) and in a
     Wayland session (headless Weston, Qt's Wayland plugin);
  5. the headless demo again in a bare root filesystem that has nothing of
     the console's, only a shell and the excluded libraries."""
import argparse
import hashlib
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(SOURCE, "tests", "integration"))
sys.path.insert(0, os.path.join(SOURCE, "packaging", "appimage"))
import appdir_closure  # noqa: E402
import appimage_runs  # noqa: E402
import demo_check  # noqa: E402
import elf_files  # noqa: E402
import make_appimage  # noqa: E402
from make_appimage import APP_ID  # noqa: E402
from appimage_runs import desktop_environment  # noqa: E402
from check_output import fail, say  # noqa: E402
# The oldest glibc the AppImage promises to run on (Debian 12; Ubuntu 24.04 has 2.39).
MAX_GLIBC = (2, 36)
# Every element the video pipelines name (devices/src/video, app/sim).
PIPELINE_ELEMENTS = ["appsrc", "appsink", "queue", "identity", "filesrc", "filesink", "videoconvert", "videotestsrc",
                     "v4l2src", "udpsrc", "udpsink", "rtph264pay", "rtph264depay", "x264enc", "h264parse",
                     "avdec_h264"]


def elf_image_size(path):
    """Where the ELF part of a 64-bit ELF file ends: its section header table."""
    with open(path, "rb") as f:
        header = f.read(64)
    if header[:4] != b"\x7fELF" or header[4] != 2:
        fail(f"{path}: not a 64-bit ELF file")
    shoff, = struct.unpack_from("<Q", header, 0x28)
    shentsize, shnum = struct.unpack_from("<HH", header, 0x3A)
    return shoff + shentsize * shnum, header


def check_digest(appimage, sections):
    """.digest_md5 holds the MD5 of the whole file with .digest_md5, .sha256_sig
    and .sig_key read as zeros (libappimage's appimage_type2_digest_md5), as
    appimagetool embeds it."""
    with open(appimage, "rb") as f:
        content = bytearray(f.read())
    offset, size = sections[".digest_md5"]
    stored = bytes(content[offset:offset + 16])
    for name in (".digest_md5", ".sha256_sig", ".sig_key"):
        start, length = sections[name]
        content[start:start + length] = bytes(length)
    expected = hashlib.md5(content).digest()
    if size != 16 or stored != expected:
        fail(f".digest_md5 ({size} bytes) holds {stored.hex()}, the file's type-2 digest is {expected.hex()}")
    return stored


def check_format(appimage):
    size, header = elf_image_size(appimage)
    if header[8:11] != b"AI\x02":
        fail(f"magic at offset 8 is {header[8:11]!r}, not b'AI\\x02'")
    with open(appimage, "rb") as f:
        f.seek(size)
        if f.read(4) != b"hsqs":
            fail(f"no squashfs ('hsqs') right after the ELF image at offset {size}")
    said = subprocess.run([appimage, "--appimage-offset"], capture_output=True, text=True, timeout=30)
    if said.returncode != 0 or said.stdout.strip() != str(size):
        fail(f"--appimage-offset said {said.stdout.strip()!r} (exit {said.returncode}), the ELF header says {size}")
    sections = elf_files.sections(appimage)
    for section in (".upd_info", ".sha256_sig", ".sig_key", ".digest_md5"):
        if section not in sections:
            fail(f"no {section} section in the runtime")
    digest = check_digest(appimage, sections)
    interpreter = elf_files.dynamic(appimage)
    if interpreter.interpreter or interpreter.needed:
        fail(f"the runtime is not static: interpreter {interpreter.interpreter!r}, needs {interpreter.needed}")
    say(f"format: magic AI\\x02 at 8, squashfs at {size} (= --appimage-offset), .upd_info, .sha256_sig, "
        f".sig_key, MD5 digest {digest.hex()} in .digest_md5, static runtime; {os.path.getsize(appimage) / 1e6:.1f} MB")
    return size


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n":
        fail(f"{path}: not a PNG file")
    return struct.unpack(">II", head[16:24])


def check_content(appimage, workdir, excluded):
    extracted = os.path.join(workdir, "squashfs-root")
    shutil.rmtree(extracted, ignore_errors=True)
    result = subprocess.run([appimage, "--appimage-extract"], cwd=workdir, capture_output=True, text=True, timeout=300)
    if result.returncode != 0:
        fail(f"--appimage-extract exited {result.returncode}: {result.stderr[-2000:]}")
    for relative in ("AppRun", f"{APP_ID}.desktop", ".DirIcon", "usr/bin/qt.conf",
                     "usr/libexec/gstreamer-1.0/gst-plugin-scanner", "usr/plugins/platforms/libqxcb.so",
                     "usr/plugins/platforms/libqoffscreen.so",
                     "usr/share/lapsurgie-console/robots/unitree_g1/g1_29dof_rev_1_0.urdf",
                     "usr/share/lapsurgie-console/robots/unitree_g1/LICENSE",
                     "usr/share/lapsurgie-console/robots/g1-bridge.json",
                     *[f"usr/bin/lapsurgie-{tool}" for tool in ("console", "sim", "kin", "calib", "replay",
                                                                "g1-bridge")]):
        if not os.path.exists(os.path.join(extracted, relative)):
            fail(f"{relative} is not in the AppImage")
    if not os.access(os.path.join(extracted, "AppRun"), os.X_OK):
        fail("AppRun is not executable")
    if png_size(os.path.join(extracted, ".DirIcon")) != (256, 256):
        fail(f".DirIcon is {png_size(os.path.join(extracted, '.DirIcon'))}, not 256x256")
    desktops = [n for n in os.listdir(extracted) if n.endswith(".desktop")]
    if desktops != [f"{APP_ID}.desktop"]:
        fail(f"the AppDir's root has desktop files {desktops}, not exactly one")
    try:  # the packager's own validation, now on what the image holds
        make_appimage.validate_metadata(extracted)
    except RuntimeError as error:
        fail(f"the metadata in the image: {error}")
    docs = os.listdir(os.path.join(extracted, "usr", "share", "doc"))
    for package in ("libqt6core", "libfastrtps", "libopencv-core", "libgstreamer1.0", "gstreamer1.0-libav"):
        if not any(d.startswith(package) and os.path.isfile(os.path.join(extracted, "usr", "share", "doc", d, "copyright"))
                   for d in docs):
            fail(f"no Debian copyright file of {package}* in usr/share/doc")
    problems, counts = appdir_closure.static_problems(extracted, excluded)
    if problems:
        fail(f"{len(problems)} unresolved dependencies:\n  " + "\n  ".join(problems[:40]))
    newest = appdir_closure.newest_host_versions(extracted)
    glibc = newest.get("GLIBC", ((0,), ""))
    if glibc[0] > MAX_GLIBC:
        fail(f"{glibc[1]} needs GLIBC_{'.'.join(map(str, glibc[0]))}: newer than the promised glibc "
             f"{'.'.join(map(str, MAX_GLIBC))}")
    say("host runtime needed: " + ", ".join(f"{prefix}_{'.'.join(map(str, v))} ({where})"
                                            for prefix, (v, where) in sorted(newest.items())))
    say(f"content: {counts['elf_files']} ELF files, {counts['dynamic']} dynamic, {counts['needed']} NEEDED entries: "
        "each inside the AppDir or on the exclude list; desktop file and AppStream metadata valid; icon 256x256")
    check_gstreamer_elements(extracted, workdir)
    return extracted


def check_gstreamer_elements(extracted, workdir):
    plugins = os.path.join(extracted, "usr", "lib", "gstreamer-1.0")
    env = {"PATH": "/usr/bin:/bin", "HOME": workdir, "GST_PLUGIN_SYSTEM_PATH_1_0": plugins, "GST_PLUGIN_PATH_1_0": "",
           "GST_PLUGIN_SCANNER_1_0": os.path.join(extracted, "usr", "libexec", "gstreamer-1.0", "gst-plugin-scanner"),
           "GST_REGISTRY_1_0": os.path.join(workdir, "gst-registry.bin")}
    missing = [e for e in PIPELINE_ELEMENTS
               if subprocess.run(["gst-inspect-1.0", "--exists", e], env=env, timeout=120).returncode != 0]
    if missing:
        fail(f"GStreamer elements not in the bundled plugins: {missing}")
    say(f"GStreamer: all {len(PIPELINE_ELEMENTS)} pipeline elements are in the bundled plugins")


def check_fuse_mount(appimage, env, workdir, version):
    """Where this machine allows FUSE mounts, the default path: mounted, not extracted."""
    if not os.path.exists("/dev/fuse") or not shutil.which("fusermount3"):
        say("FUSE: no /dev/fuse or fusermount3 here, the mount path was not tried (extract-and-run was)")
        return
    mounted_env = {k: v for k, v in env.items() if k != "APPIMAGE_EXTRACT_AND_RUN"}
    started = time.monotonic()
    out = subprocess.run([appimage, "--version"], capture_output=True, text=True, env=mounted_env, timeout=120,
                         cwd=workdir)
    if out.returncode != 0 or f"LapSurgie {version}" not in out.stdout:
        fail(f"--version through a FUSE mount: exit {out.returncode}\n{out.stdout}\n{out.stderr[-2000:]}")
    if "falling back to extract-and-run" in out.stderr:
        say(f"FUSE: this machine refused the mount, the runtime extracted instead: {out.stderr.strip()}")
        return
    say(f"FUSE: --version through the mounted image ({time.monotonic() - started:.1f} s)")


def run_tools(appimage, env, workdir, version):
    started = time.monotonic()
    out = subprocess.run([appimage, "--version"], capture_output=True, text=True, env=env, timeout=120, cwd=workdir)
    if out.returncode != 0 or f"LapSurgie {version}" not in out.stdout or "Fast DDS" not in out.stdout \
            or "GStreamer 1." not in out.stdout or "Qt 6." not in out.stdout:
        fail(f"--version under a cleared environment: exit {out.returncode}\n{out.stdout}\n{out.stderr[-2000:]}")
    say(f"--version ({time.monotonic() - started:.1f} s, extract and run): "
        + "; ".join(out.stdout.strip().splitlines()))
    check_fuse_mount(appimage, env, workdir, version)
    link = os.path.join(workdir, "bin", "lapsurgie-kin")
    os.makedirs(os.path.dirname(link), exist_ok=True)
    if os.path.lexists(link):
        os.remove(link)
    os.symlink(appimage, link)
    kin = subprocess.run([link, "fk"], input='{"rcm":[0,0,0],"handle":{"p":[0.05,0,0.25],"q":[0,0,0,1]}}\n',
                         capture_output=True, text=True, env=env, timeout=120, cwd=workdir)
    if kin.returncode != 0 or '"status":"ok"' not in kin.stdout:
        fail(f"lapsurgie-kin through an argv[0] link: exit {kin.returncode}\n{kin.stdout}\n{kin.stderr[-2000:]}")
    say(f"argv[0] link lapsurgie-kin fk: {kin.stdout.strip()[:120]}")
    for tool, usage in (("sim", "usage: lapsurgie-sim"), ("calib", "lapsurgie-calib"),
                        ("g1-bridge", "usage: lapsurgie-g1-bridge")):
        helped = subprocess.run([appimage, tool, "--help"], capture_output=True, text=True, env=env, timeout=120)
        if usage not in helped.stdout + helped.stderr:
            fail(f"'{tool} --help' through the AppImage: exit {helped.returncode}\n{helped.stdout}{helped.stderr}")
    say("subcommands sim, calib and g1-bridge reach their programs")
    # The bridge with the URDF compiled in: started, it waits for the robot; --run-for ends it.
    bridge = subprocess.run([appimage, "g1-bridge", "--run-for", "1", "--loopback-only", "--robot-domain", "229",
                             "--console-domain", "230"], capture_output=True, text=True, env=env, timeout=120)
    if bridge.returncode != 0 or "g1_29dof_rev_1_0" not in bridge.stderr:
        fail(f"'g1-bridge --run-for 1' through the AppImage: exit {bridge.returncode}\n{bridge.stderr[-2000:]}")
    say("lapsurgie-g1-bridge ran from the AppImage with its shipped URDF (g1_29dof_rev_1_0)")


def run_demo(appimage, env, excluded, build_dir, seconds):
    watcher = appdir_closure.MapWatcher([os.path.realpath(build_dir)])
    watcher.start()
    started = time.monotonic()
    report = demo_check.run_checked(appimage, ["--headless", "--run-for", str(seconds), "--quiet"], seconds, env,
                                    "appimage headless")
    watcher.stop.set()
    watcher.join()
    say(f"headless demo through the AppImage: {time.monotonic() - started:.1f} s, report checked "
        f"({report['arms']['left']['published_commands']} + {report['arms']['right']['published_commands']} commands)")
    for program in ("lapsurgie-console", "lapsurgie-sim"):
        if program not in watcher.mapped:
            fail(f"no {program} process from the extracted AppImage was seen running")
    problems = appdir_closure.runtime_problems(watcher.mapped, watcher.roots, appdir_closure.host_allowance(excluded),
                                               excluded)
    if problems:
        fail(f"{len(problems)} host libraries loaded:\n  " + "\n  ".join(problems[:40]))
    counts = ", ".join(f"{p} {len(m)}" for p, m in sorted(watcher.mapped.items()))
    say(f"mapped files seen ({counts}): every one from the AppDir or excluded")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build-dir", required=True)
    parser.add_argument("--runtime", required=True)
    parser.add_argument("--workdir", required=True)
    parser.add_argument("--seconds", type=float, default=16.0, help="how long the headless demo runs")
    args = parser.parse_args()

    workdir = os.path.abspath(args.workdir)
    os.makedirs(workdir, exist_ok=True)
    started = time.monotonic()
    built = subprocess.run([sys.executable, os.path.join(SOURCE, "packaging", "appimage", "make_appimage.py"),
                            "--build-dir", args.build_dir, "--runtime", args.runtime, "--output-dir", workdir],
                           capture_output=True, text=True)
    print(built.stdout, end="")
    if built.returncode != 0:
        fail(f"make_appimage.py exited {built.returncode}:\n{built.stderr[-3000:]}")
    images = [n for n in os.listdir(workdir) if n.endswith("-x86_64.AppImage")]
    version = re.match(r"LapSurgie_Console-(.+)-x86_64\.AppImage$", images[0]).group(1) if len(images) == 1 else None
    if not version:
        fail(f"expected one LapSurgie_Console-<version>-x86_64.AppImage in {workdir}, found {images}")
    appimage = os.path.join(workdir, images[0])
    say(f"built {images[0]} in {time.monotonic() - started:.0f} s")

    excluded = elf_files.load_excludelist(os.path.join(SOURCE, "packaging", "appimage", "excludelist"))
    check_format(appimage)
    check_content(appimage, workdir, excluded)

    home = tempfile.mkdtemp(prefix="home-", dir=workdir)
    runtime_dir = tempfile.mkdtemp(prefix="run-", dir=workdir)
    env = desktop_environment(home, runtime_dir)
    run_tools(appimage, env, workdir, version)
    run_demo(appimage, env, excluded, args.build_dir, args.seconds)
    appimage_runs.run_window_demo(appimage, env, workdir, args.seconds)
    appimage_runs.run_wayland_demo(appimage, env, workdir, args.seconds)
    appimage_runs.run_in_bare_root(appimage, workdir, excluded, args.seconds)
    say("PASS")


if __name__ == "__main__":
    main()
