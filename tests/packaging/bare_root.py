"""A bare root filesystem for running the AppImage as on a user's machine that
has nothing of the console's: only a shell and the few tools AppRun uses, the
libraries on the exclude list (the ones the AppImage expects of a desktop:
glibc, libstdc++, OpenGL, X11, fontconfig, ...) with what they need, and a
font. No Qt, GStreamer, Fast DDS, OpenCV or Ceres. Built from this machine's
own files in a few seconds, then entered with chroot in a private mount
namespace (unshare), so that its /proc, /dev and /dev/shm mounts vanish with
the process."""
import os
import shutil
import subprocess

import appdir_closure

# What AppRun runs besides the programs (POSIX sh, coreutils), and env.
TOOLS = ["/bin/sh", "/usr/bin/basename", "/usr/bin/dirname", "/usr/bin/readlink", "/usr/bin/env"]
FONT_FILES = ["/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"]


def _copy_file(path, root):
    """Copies a host file to the same path under root, recreating the links on the way."""
    target = root + path
    if os.path.lexists(target):
        return
    os.makedirs(os.path.dirname(target), exist_ok=True)
    if os.path.islink(path):
        link = os.readlink(path)
        os.symlink(link, target)
        _copy_file(os.path.normpath(os.path.join(os.path.dirname(path), link)), root)
    else:
        shutil.copy2(path, target)


def build(root, excluded):
    """Makes root (replacing it) and returns the excluded libraries it holds."""
    if os.path.exists(root):
        shutil.rmtree(root)
    # The merged-/usr links of Debian 12: /bin, /lib, /lib64, /sbin into /usr.
    os.makedirs(root)
    for name in ("bin", "lib", "lib64", "sbin"):
        if os.path.islink("/" + name):
            os.makedirs(os.path.join(root, "usr", name), exist_ok=True)
            os.symlink(os.readlink("/" + name), os.path.join(root, name))
    libraries = appdir_closure.excluded_on_host(excluded)
    for path in TOOLS + libraries + sorted(appdir_closure.host_dependencies(TOOLS + libraries)) + FONT_FILES:
        _copy_file(path, root)
    shutil.copytree("/etc/fonts", root + "/etc/fonts", symlinks=True)
    for directory in ("proc", "dev", "tmp", "root", "opt", "var/cache/fontconfig"):
        os.makedirs(os.path.join(root, directory), exist_ok=True)
    os.chmod(os.path.join(root, "tmp"), 0o1777)
    with open(os.path.join(root, "etc", "passwd"), "w") as f:
        f.write("root:x:0:0:root:/root:/bin/sh\n")
    with open(os.path.join(root, "etc", "group"), "w") as f:
        f.write("root:x:0:\n")
    subprocess.run(["/sbin/ldconfig", "-r", root], check=True)
    return [os.path.basename(p) for p in libraries]


def usable():
    """Why a bare root cannot be entered here (empty when it can)."""
    if os.geteuid() != 0:
        return "chroot and mounts need root"
    if not shutil.which("unshare"):
        return "unshare (util-linux) is missing"
    return ""


def command(root, env, argv):
    """argv run inside root with exactly env, in a private mount namespace."""
    setup = ("mount -t proc proc \"$0/proc\" && mount --rbind /dev \"$0/dev\" && "
             "mount -t tmpfs -o mode=1777 shm \"$0/dev/shm\" && exec chroot \"$0\" /usr/bin/env -i \"$@\"")
    assignments = [f"{key}={value}" for key, value in sorted(env.items())]
    return ["unshare", "--mount", "--propagation", "private", "sh", "-c", setup, root, *assignments, *argv]
