"""Is an AppDir self-contained? Two independent looks:

- statically: every ELF file's NEEDED libraries resolve through its own
  RUNPATH to a file inside the AppDir, or are on the exclude list, and no
  RUNPATH leads out of the AppDir;
- at run time: every shared object a running program of the AppDir has
  mapped comes from the AppDir, or from the host only as an excluded library
  or something an excluded library itself pulls in (libGL's driver, say).
  MapWatcher samples those mappings while the AppImage's programs run."""
import os
import re
import subprocess
import sys
import threading

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "packaging", "appimage"))
import elf_files  # noqa: E402

LOADER = "/lib64/ld-linux-x86-64.so.2"
SHARED_OBJECT = re.compile(r"\.so(\.[0-9.]+)?$")


def _inside(path, root):
    return os.path.commonpath([os.path.realpath(path), os.path.realpath(root)]) == os.path.realpath(root)


def static_problems(root, excluded):
    """(problems, counts): what does not resolve inside root, and how many files/links were checked."""
    problems = []
    files = elf_files.elf_files(root)
    dynamic_count = 0
    needed_count = 0
    for path in files:
        relative = os.path.relpath(path, root)
        info = elf_files.dynamic(path)
        if info.rpath:
            problems.append(f"{relative}: has DT_RPATH {info.rpath} (only RUNPATH with $ORIGIN is expected)")
        if info.interpreter and info.interpreter != LOADER:
            problems.append(f"{relative}: interpreter {info.interpreter}, not {LOADER}")
        if not info.needed:
            continue
        dynamic_count += 1
        directories = []
        for entry in info.runpath:
            if "$ORIGIN" not in entry and "${ORIGIN}" not in entry:
                problems.append(f"{relative}: RUNPATH entry {entry!r} is not relative to $ORIGIN")
                continue
            directory = elf_files.expand_origin(entry, path)
            if not _inside(directory, root):
                problems.append(f"{relative}: RUNPATH entry {entry!r} leads out of the AppDir ({directory})")
                continue
            directories.append(directory)
        for name in info.needed:
            needed_count += 1
            if name in excluded:
                continue
            if not any(os.path.isfile(os.path.join(d, name)) and _inside(os.path.join(d, name), root)
                       for d in directories):
                problems.append(f"{relative}: needs {name}: not in its RUNPATH inside the AppDir "
                                f"({info.runpath or 'no RUNPATH'}) and not on the exclude list")
    return problems, {"elf_files": len(files), "dynamic": dynamic_count, "needed": needed_count}


# Where Debian keeps libraries; with merged /usr both name one directory.
HOST_LIBRARY_DIRECTORIES = ("/usr/lib/x86_64-linux-gnu", "/lib/x86_64-linux-gnu")


def excluded_on_host(excluded):
    """The excluded libraries this machine has, each once (from the first directory holding it)."""
    found = []
    for name in sorted(excluded):
        for directory in HOST_LIBRARY_DIRECTORIES:
            if os.path.exists(os.path.join(directory, name)):
                found.append(os.path.join(directory, name))
                break
    return found


def host_dependencies(paths):
    """Every file the given programs and libraries need (the loader too), as ldd here resolves them."""
    needed = set()
    for path in paths:
        listing = subprocess.run(["ldd", path], capture_output=True, text=True).stdout
        for line in listing.splitlines():
            target = line.split("=>", 1)[-1].strip().split(" (")[0].strip()
            if target.startswith("/"):
                needed.add(target)
    return needed


def host_allowance(excluded):
    """Host files a bundled program may map: the excluded libraries present on
    this machine, the graphics drivers libglvnd loads, and all they need."""
    roots = excluded_on_host(excluded)
    for directory in {os.path.realpath(d) for d in HOST_LIBRARY_DIRECTORIES}:
        dri = os.path.join(directory, "dri")
        if os.path.isdir(dri):
            roots += [os.path.join(dri, n) for n in os.listdir(dri) if n.endswith(".so")]
        for driver in ("libEGL_mesa.so.0", "libGLX_mesa.so.0"):
            if os.path.exists(os.path.join(directory, driver)):
                roots.append(os.path.join(directory, driver))
    return {os.path.realpath(path) for path in roots + sorted(host_dependencies(roots))}


def mapped_objects(pid):
    """The shared objects (paths) process pid has mapped; empty if it is gone."""
    found = set()
    try:
        with open(f"/proc/{pid}/maps") as f:
            for line in f:
                parts = line.split(None, 5)
                if len(parts) == 6 and parts[5].startswith("/"):
                    path = parts[5].strip()
                    if SHARED_OBJECT.search(os.path.basename(path)) or os.access(path, os.X_OK):
                        found.add(path)
    except OSError:
        pass
    return found


def runtime_problems(mapped_by_program, root_of, allowed, excluded):
    """mapped_by_program: {program: set(paths)}; root_of: {program: AppDir root}."""
    problems = []
    for program, paths in sorted(mapped_by_program.items()):
        root = root_of[program]
        for path in sorted(paths):
            if path.endswith(" (deleted)"):
                path = path[: -len(" (deleted)")]
            if _inside(path, root):
                continue
            if os.path.basename(path) in excluded or os.path.realpath(path) in allowed:
                continue
            if "/gconv/" in path:  # glibc's own character-set modules, loaded by the host's glibc
                continue
            problems.append(f"{program} mapped {path} from the host: neither bundled nor excluded")
    return problems


def newest_host_versions(root):
    """The newest symbol version each host-provided runtime (glibc, libstdc++,
    libgcc) must offer for every ELF file under root: {prefix: (version tuple, file)}."""
    pattern = re.compile(r"Name: (GLIBC|GLIBCXX|CXXABI|GCC)_([0-9.]+)\b")
    newest = {}
    for path in elf_files.elf_files(root):
        listing = subprocess.run(["readelf", "-V", "-W", path], capture_output=True, text=True).stdout
        for prefix, version in pattern.findall(listing):
            key = tuple(int(part) for part in version.split("."))
            if prefix not in newest or key > newest[prefix][0]:
                newest[prefix] = (key, os.path.relpath(path, root))
    return newest


class MapWatcher(threading.Thread):
    """Collects the shared objects mapped by every program running from an extracted AppImage."""
    PROGRAM = re.compile(r"^(?P<root>.*)/usr/bin/(?P<name>lapsurgie-[a-z]+)$")

    def __init__(self, excluded_dirs):
        super().__init__(daemon=True)
        self.stop = threading.Event()
        self.mapped = {}
        self.roots = {}
        self.excluded_dirs = excluded_dirs

    def run(self):
        while not self.stop.wait(0.25):
            for entry in os.listdir("/proc"):
                if not entry.isdigit():
                    continue
                try:
                    exe = os.readlink(f"/proc/{entry}/exe")
                except OSError:
                    continue
                match = self.PROGRAM.match(exe)
                if not match or any(exe.startswith(d) for d in self.excluded_dirs):
                    continue
                name = match.group("name")
                self.roots[name] = match.group("root")
                self.mapped.setdefault(name, set()).update(mapped_objects(int(entry)))
