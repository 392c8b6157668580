"""Portable home and configuration of the AppImage runtime, for
runtime_check.py: --appimage-portable-home / --appimage-portable-config make
"<AppImage>.home" / "<AppImage>.config", and while they exist AppRun runs
with HOME / XDG_CONFIG_HOME pointing there (also through an argv[0] link)."""
import os
import shutil


def check_portable(appimage, link, tmpdir, check, run, parse_report):
    env = dict(os.environ, TMPDIR=tmpdir, APPIMAGE_EXTRACT_AND_RUN="1")
    env.pop("XDG_CONFIG_HOME", None)
    home, config = appimage + ".home", appimage + ".config"

    def report(argv0, label):
        r = run([argv0], env=env)
        check(r.returncode == 0, f"portable: {label}: AppRun ran (exit {r.returncode}, {r.stderr.strip()!r})")
        check("portable" not in r.stdout, f"portable: {label}: the runtime's note is not in AppRun's stdout")
        return parse_report(r.stdout)[1], r.stderr

    seen, _ = report(appimage, "no portable directory")
    check(seen.get("HOME") == env["HOME"] and seen.get("XDG_CONFIG_HOME") == "",
          f"portable: without the directories HOME and XDG_CONFIG_HOME are untouched ({seen.get('HOME')!r}, "
          f"{seen.get('XDG_CONFIG_HOME')!r})")

    for flag, path in (("--appimage-portable-home", home), ("--appimage-portable-config", config)):
        for attempt in ("created", "already there"):
            r = run([appimage, flag])
            check(r.returncode == 0 and r.stdout == path + "\n" and os.path.isdir(path),
                  f"portable: {flag} ({attempt}) prints {path!r} (exit {r.returncode}, {r.stdout!r}, "
                  f"{r.stderr.strip()!r})")
    for argv0, label in ((appimage, "the file"), (link, "an argv[0] link")):
        seen, stderr = report(argv0, label)
        check(seen.get("HOME") == home and seen.get("XDG_CONFIG_HOME") == config,
              f"portable: through {label} HOME and XDG_CONFIG_HOME are the portable directories "
              f"({seen.get('HOME')!r}, {seen.get('XDG_CONFIG_HOME')!r})")
        check(f"HOME is the portable directory '{home}'" in stderr
              and f"XDG_CONFIG_HOME is the portable directory '{config}'" in stderr,
              f"portable: through {label} the runtime says so on stderr ({stderr.strip()!r})")

    # A file in the way is refused by the flag and ignored by a run.
    shutil.rmtree(config)
    with open(config, "w") as f:
        f.write("not a directory\n")
    r = run([appimage, "--appimage-portable-config"])
    check(r.returncode == 1 and "is not a directory" in r.stderr and config in r.stderr,
          f"portable: a file named {os.path.basename(config)!r} is refused, named ({r.returncode}, "
          f"{r.stderr.strip()!r})")
    seen, _ = report(appimage, "a file in the way")
    check(seen.get("HOME") == home and seen.get("XDG_CONFIG_HOME") == "",
          f"portable: a file named .config is not a configuration directory ({seen.get('XDG_CONFIG_HOME')!r})")
    os.remove(config)
    shutil.rmtree(home)
