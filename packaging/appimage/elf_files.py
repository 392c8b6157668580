"""What the AppImage tools need to know about ELF files: which files are ELF,
their dynamic section (NEEDED, RUNPATH/RPATH, SONAME, as readelf prints it),
their sections' file offsets and the exclude list of libraries that are never
bundled."""
import os
import re
import subprocess
from dataclasses import dataclass, field

_DYNAMIC_ENTRY = re.compile(r"\((NEEDED|RUNPATH|RPATH|SONAME)\)\s+[^\[]*\[(.*)\]")
# readelf -SW: [Nr] Name Type Address Off Size ...
_SECTION = re.compile(r"\[\s*\d+\]\s+(\S+)\s+\S+\s+[0-9a-f]+\s+([0-9a-f]+)\s+([0-9a-f]+)")


@dataclass
class Dynamic:
    needed: list = field(default_factory=list)
    runpath: list = field(default_factory=list)  # DT_RUNPATH entries, as written
    rpath: list = field(default_factory=list)  # DT_RPATH entries, as written
    soname: str = ""
    interpreter: str = ""


def is_elf(path):
    """A regular file (not a link) that starts with the ELF magic."""
    if os.path.islink(path) or not os.path.isfile(path):
        return False
    with open(path, "rb") as f:
        return f.read(4) == b"\x7fELF"


def elf_files(root):
    """Every ELF file under root, sorted."""
    found = []
    for directory, _, names in os.walk(root):
        for name in names:
            path = os.path.join(directory, name)
            if is_elf(path):
                found.append(path)
    return sorted(found)


def _readelf(option, path):
    result = subprocess.run(["readelf", "-W", option, path], capture_output=True, text=True)
    if result.returncode != 0:
        raise RuntimeError(f"readelf {option} {path}: {result.stderr.strip()}")
    return result.stdout


def dynamic(path):
    """The dynamic section of an ELF file (empty for a static executable)."""
    info = Dynamic()
    for line in _readelf("-d", path).splitlines():
        match = _DYNAMIC_ENTRY.search(line)
        if not match:
            continue
        kind, value = match.groups()
        if kind == "NEEDED":
            info.needed.append(value)
        elif kind == "RUNPATH":
            info.runpath = [entry for entry in value.split(":") if entry]
        elif kind == "RPATH":
            info.rpath = [entry for entry in value.split(":") if entry]
        else:
            info.soname = value
    interpreter = re.search(r"Requesting program interpreter: ([^\]]+)\]", _readelf("-l", path))
    if interpreter:
        info.interpreter = interpreter.group(1)
    return info


def sections(path):
    """Section name → (file offset, size) in bytes."""
    return {m.group(1): (int(m.group(2), 16), int(m.group(3), 16))
            for m in _SECTION.finditer(_readelf("-S", path))}


def expand_origin(entry, elf_path):
    """A RUNPATH entry with $ORIGIN (or ${ORIGIN}) replaced by the file's directory."""
    origin = os.path.dirname(os.path.abspath(elf_path))
    return os.path.normpath(entry.replace("${ORIGIN}", origin).replace("$ORIGIN", origin))


def load_excludelist(path):
    """The sonames in an exclude list file (one per line, '#' comments)."""
    names = set()
    with open(path) as f:
        for line in f:
            name = line.split("#", 1)[0].strip()
            if name:
                names.add(name)
    if not names:
        raise RuntimeError(f"{path}: no library names in the exclude list")
    return names
