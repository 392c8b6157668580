"""The AppImage's demo runs beyond the plain headless one (appimage_check.py):
in a window on X11 (Xvfb) and on Wayland (headless Weston), and headless in a
bare root filesystem that has nothing of the console's. Each report is
checked as integration.console_demo checks it."""
import json
import os
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "integration"))
import appdir_closure  # noqa: E402
import bare_root  # noqa: E402
import demo_check  # noqa: E402
from check_output import fail, say  # noqa: E402


def desktop_environment(home, runtime_dir):
    """A cleared environment with only what a desktop session sets, offscreen."""
    return {"HOME": home, "USER": "surgeon", "LOGNAME": "surgeon", "SHELL": "/bin/sh",
            "PATH": "/usr/local/bin:/usr/bin:/bin", "LANG": "C.UTF-8", "XDG_RUNTIME_DIR": runtime_dir,
            "XDG_DATA_DIRS": "/usr/local/share:/usr/share", "XDG_CONFIG_DIRS": "/etc/xdg",
            "QT_QPA_PLATFORM": "offscreen", "APPIMAGE_EXTRACT_AND_RUN": "1"}


def run_in_bare_root(appimage, workdir, excluded, seconds):
    """The demo on a root filesystem with nothing but a shell and the excluded libraries."""
    why = bare_root.usable()
    if why:
        fail(f"cannot build the bare root to run the AppImage in: {why}")
    root = os.path.join(workdir, "bare-root")
    held = bare_root.build(root, excluded)
    if any(n.startswith(("libQt6", "libgst", "libfastrtps", "libopencv", "libceres")) for n in os.listdir(
            os.path.join(root, "usr", "lib", "x86_64-linux-gnu"))):
        fail(f"{root}: the bare root holds the console's own libraries")
    shutil.copy2(appimage, os.path.join(root, "opt"))
    inside = "/opt/" + os.path.basename(appimage)
    os.makedirs(os.path.join(root, "tmp", "run"), mode=0o700, exist_ok=True)
    env = desktop_environment("/root", "/tmp/run")
    say(f"bare root {root}: a shell, {len(held)} of the {len(excluded)} excluded libraries and what they need")
    version = subprocess.run(bare_root.command(root, env, [inside, "--version"]), capture_output=True, text=True,
                             timeout=120)
    if version.returncode != 0 or "Fast DDS" not in version.stdout:
        fail(f"--version in the bare root: exit {version.returncode}\n{version.stdout}{version.stderr[-2000:]}")
    report_file = os.path.join(root, "tmp", "report.json")
    argv = [inside, "--demo", "--headless", "--run-for", str(seconds), "--quiet", "--report", "/tmp/report.json"]
    demo_check.checked_runs(lambda: demo_report(bare_root.command(root, env, argv), report_file, seconds), "bare root headless")
    say("the demo ran on a root filesystem without any of the console's libraries: self-contained")


def demo_report(command, report_file, seconds, env=None):
    """Runs one demo command and returns the report it wrote."""
    if os.path.exists(report_file):
        os.remove(report_file)
    demo = subprocess.run(command, capture_output=True, text=True, timeout=seconds + 120, env=env)
    if demo.returncode != 0 or not os.path.exists(report_file):
        fail(f"{' '.join(command[-8:])} exited {demo.returncode}:\n{demo.stderr[-3000:]}")
    with open(report_file) as f:
        return json.load(f)


def run_window_demo(appimage, env, workdir, seconds):
    """The window demo on an X server (Xvfb with Mesa's OpenGL): the bundled xcb
    platform plugin and GL integration with the host's libGL, video drawn by the GL view."""
    xvfb_run = shutil.which("xvfb-run")
    if not xvfb_run:
        fail("xvfb-run is missing (Debian package xvfb)")
    report_file = os.path.join(workdir, "window-report.json")
    assignments = [f"{k}={v}" for k, v in sorted(env.items()) if k != "QT_QPA_PLATFORM"] + ["QT_QPA_PLATFORM=xcb"]
    # xvfb-run gives its child DISPLAY and XAUTHORITY, as a desktop session would.
    inner = 'exec env -i DISPLAY="$DISPLAY" XAUTHORITY="$XAUTHORITY" "$@"'
    command = [xvfb_run, "-a", "-s", "-screen 0 1920x1080x24", "sh", "-c", inner, "sh", *assignments, appimage,
               "--demo", "--quit-after", str(seconds), "--report", report_file]
    report = demo_check.checked_runs(lambda: demo_report(command, report_file, seconds), "window on X11")
    view = report["video"].get("view")
    if view != "opengl" or report["video"]["presented_at"] != "on screen":
        fail(f"window on X11: frames drawn by the {view!r} view ({report['video']['presented_at']}), not OpenGL on screen")
    say(f"window on X11 (xcb, Mesa OpenGL): {report['video']['presented']} frames drawn by the OpenGL view, "
        f"GUI thread {100 * report['gui']['thread_cpu_share_of_core']:.1f} % of a core")


def start_weston(runtime_dir):
    """A headless Wayland compositor (Weston) on a socket in runtime_dir."""
    weston = shutil.which("weston")
    if not weston:
        fail("weston is missing (Debian package weston)")
    socket = "wayland-appimage-test"
    process = subprocess.Popen([weston, "--backend=headless-backend.so", f"--socket={socket}", "--no-config",
                                "--width=1920", "--height=1080"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                               text=True, env={"XDG_RUNTIME_DIR": runtime_dir, "PATH": "/usr/bin:/bin"})
    deadline = time.monotonic() + 20.0
    while not os.path.exists(os.path.join(runtime_dir, socket)):
        if process.poll() is not None or time.monotonic() > deadline:
            process.kill()
            fail(f"weston did not open its socket: {process.communicate()[1][-2000:]}")
        time.sleep(0.05)
    return process, socket


def run_wayland_demo(appimage, env, workdir, seconds):
    """The window demo in a Wayland session (headless Weston): Qt must choose the
    bundled Wayland platform plugin by itself, as in a desktop's Wayland session."""
    weston, socket = start_weston(env["XDG_RUNTIME_DIR"])
    wayland_env = {k: v for k, v in env.items() if k != "QT_QPA_PLATFORM"}
    wayland_env.update(WAYLAND_DISPLAY=socket, XDG_SESSION_TYPE="wayland")
    report_file = os.path.join(workdir, "wayland-report.json")
    command = [appimage, "--demo", "--quit-after", str(seconds), "--report", report_file]
    watcher = appdir_closure.MapWatcher([])
    watcher.start()
    try:
        report = demo_check.checked_runs(lambda: demo_report(command, report_file, seconds, wayland_env), "window on Wayland")
    finally:
        watcher.stop.set()
        watcher.join()
        weston.terminate()
        weston.wait()
    platforms = sorted({os.path.basename(p) for p in watcher.mapped.get("lapsurgie-console", set())
                        if "/plugins/platforms/" in p})
    if not any(name.startswith("libqwayland") for name in platforms):
        fail(f"window on Wayland: the console loaded the platform plugins {platforms}, not Qt's Wayland one")
    if report["video"].get("view") != "opengl":
        fail(f"window on Wayland: frames drawn by the {report['video'].get('view')!r} view, not OpenGL")
    say(f"window on Wayland (headless Weston): platform {', '.join(platforms)}, "
        f"{report['video']['presented']} frames drawn by the OpenGL view")
