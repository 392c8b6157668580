"""The test AppDir for runtime_check.py and helpers to compare trees and
read the mount table."""
import hashlib
import os
import random
import re
import stat

APPRUN = r"""#!/bin/sh
# Test AppRun: reports what the runtime gave it, then exits with $RT_EXIT_CODE.
for arg in "$@"; do printf 'ARG:%s\n' "$arg"; done
printf 'APPIMAGE=%s\nAPPDIR=%s\nARGV0=%s\nOWD=%s\n' "$APPIMAGE" "$APPDIR" "$ARGV0" "$OWD"
printf 'HOME=%s\nXDG_CONFIG_HOME=%s\n' "$HOME" "$XDG_CONFIG_HOME"
printf 'APPDIR_MODE=%s\n' "$(stat -c %a "$APPDIR")"
[ -x "$APPDIR/usr/bin/lapsurgie-tool" ] && echo 'TOOL_EXECUTABLE=yes'
for fd in /proc/$$/fd/*; do printf 'FD:%s\n' "$(readlink "$fd")"; done
[ -n "$RT_MOUNTINFO_OUT" ] && cat /proc/self/mountinfo > "$RT_MOUNTINFO_OUT"
if [ -n "$RT_BACKGROUND_PID" ]; then  # a leftover process still inside APPDIR
    sh -c 'cd "$1" && echo "$$" > "$2" && exec sleep 30' sh "$APPDIR" "$RT_BACKGROUND_PID" \
        >/dev/null 2>&1 &
    while [ ! -s "$RT_BACKGROUND_PID" ]; do sleep 0.01; done
fi
if [ -n "$RT_WAIT_FOR_TERM" ]; then
    trap 'echo got-term > "$RT_MARKER"; kill "$sleeper" 2>/dev/null; exit 42' TERM
    sleep 60 & sleeper=$!
    echo "$$ $sleeper" > "$RT_READY.tmp" && mv "$RT_READY.tmp" "$RT_READY"
    wait "$sleeper"
    exit 0
fi
exit "${RT_EXIT_CODE:-0}"
"""



def build_appdir(appdir, seed):
    rng = random.Random(seed)
    os.makedirs(os.path.join(appdir, "usr/bin"))
    deep = os.path.join(appdir, "usr/share/lapsurgie/data/deeper/deepest")
    os.makedirs(deep)
    os.makedirs(os.path.join(appdir, "usr/lib/empty dir"))
    with open(os.path.join(appdir, "AppRun"), "w") as f:
        f.write(APPRUN)
    os.chmod(os.path.join(appdir, "AppRun"), 0o755)
    with open(os.path.join(appdir, "usr/bin/lapsurgie-tool"), "w") as f:
        f.write("#!/bin/sh\necho tool\n")
    os.chmod(os.path.join(appdir, "usr/bin/lapsurgie-tool"), 0o750)
    with open(os.path.join(appdir, "usr/share/lapsurgie/file with spaces.txt"), "w") as f:
        f.write("spaces are fine\n")
    with open(os.path.join(appdir, "usr/share/lapsurgie/private.key"), "w") as f:
        f.write("secret\n")
    os.chmod(os.path.join(appdir, "usr/share/lapsurgie/private.key"), 0o600)
    with open(os.path.join(deep, "random.bin"), "wb") as f:
        f.write(rng.randbytes(3 * 1024 * 1024))
    many = os.path.join(appdir, "usr/share/lapsurgie/many")
    os.makedirs(many)
    for i in range(300):
        with open(os.path.join(many, f"file-{i:03d}.dat"), "wb") as f:
            f.write(rng.randbytes(rng.randrange(0, 9000)))
    with open(os.path.join(appdir, "lapsurgie-test.desktop"), "w") as f:
        f.write("[Desktop Entry]\nType=Application\nName=Test\nExec=lapsurgie-tool\n")
    os.makedirs(os.path.join(appdir, "usr/share/applications"))
    with open(os.path.join(appdir, "usr/share/applications/nested.desktop"), "w") as f:
        f.write("[Desktop Entry]\nType=Application\nName=Nested\n")
    os.symlink("lapsurgie-tool", os.path.join(appdir, "usr/bin/tool-link"))
    os.symlink("../share/lapsurgie/file with spaces.txt", os.path.join(appdir, "usr/bin/spaced-link"))
    os.symlink("/etc/hostname", os.path.join(appdir, "absolute-link"))
    os.symlink("does/not/exist", os.path.join(appdir, "usr/lib/dangling-link"))


def tree_manifest(root):
    """path -> (kind, mode, content hash or link target), symlinks not followed."""
    manifest = {}
    for dirpath, dirnames, filenames in os.walk(root):
        for name in dirnames + filenames:
            full = os.path.join(dirpath, name)
            rel = os.path.relpath(full, root)
            st = os.lstat(full)
            if stat.S_ISLNK(st.st_mode):
                manifest[rel] = ("link", None, os.readlink(full))
            elif stat.S_ISDIR(st.st_mode):
                manifest[rel] = ("dir", stat.S_IMODE(st.st_mode), None)
            else:
                with open(full, "rb") as f:
                    digest = hashlib.sha256(f.read()).hexdigest()
                manifest[rel] = ("file", stat.S_IMODE(st.st_mode), digest)
    return manifest


def unescape_mountinfo(field):
    return re.sub(r"\\([0-7]{3})", lambda m: chr(int(m.group(1), 8)), field)


def fuse_mounts(mountinfo_text):
    """mount point -> filesystem type, for FUSE mounts."""
    mounts = {}
    for line in mountinfo_text.splitlines():
        fields = line.split()
        sep = fields.index("-")
        if fields[sep + 1].startswith("fuse"):
            mounts[unescape_mountinfo(fields[4])] = fields[sep + 1]
    return mounts
