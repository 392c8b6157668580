#!/usr/bin/env python3
"""Builds LapSurgie_Console-<version>-x86_64.AppImage from a configured and
built CMake build directory, with Debian's tools only (no appimagetool or
linuxdeploy exists in Debian 12):

  1. `cmake --install` into AppDir/usr (stripped);
  2. the Qt and GStreamer plugins and every library they and the programs need,
     except the exclude list (appdir_deploy.py), RUNPATHs set with patchelf,
     and the Debian copyright file of each package they came from;
  3. AppRun, the .desktop file, the icon and .DirIcon at the AppDir's root,
     validated with desktop-file-validate and appstreamcli;
  4. mksquashfs (zstd) appended to the project's type-2 runtime, and the MD5
     digest embedded in .digest_md5 as appimagetool does.

Usage: make_appimage.py --build-dir build/release --runtime FILE --output-dir DIR"""
import argparse
import hashlib
import os
import re
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import appdir_deploy  # noqa: E402
import elf_files  # noqa: E402

APP_ID = "org.lapsurgie.Console"
# libappimage's type-2 digest reads these sections as zero bytes, so a digest
# or a signature written later does not change it.
DIGEST_SKIPPED_SECTIONS = (".digest_md5", ".sha256_sig", ".sig_key")


def log(message):
    print(message, flush=True)


def run(command, **kwargs):
    result = subprocess.run(command, capture_output=True, text=True, **kwargs)
    if result.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} exited {result.returncode}:\n{result.stdout}{result.stderr}")
    return result.stdout


def project_version(build_dir):
    cache = os.path.join(build_dir, "CMakeCache.txt")
    try:
        with open(cache) as f:
            match = re.search(r"^CMAKE_PROJECT_VERSION:STATIC=(.+)$", f.read(), re.MULTILINE)
    except OSError as error:
        raise RuntimeError(f"{cache}: {error.strerror}: configure the build directory first") from error
    if not match:
        raise RuntimeError(f"{cache}: no CMAKE_PROJECT_VERSION")
    return match.group(1).strip()


def install_tree(build_dir, appdir):
    if os.path.exists(appdir):
        shutil.rmtree(appdir)
    os.makedirs(appdir)
    run(["cmake", "--install", build_dir, "--prefix", os.path.join(appdir, "usr"), "--strip"])
    programs = sorted(os.listdir(os.path.join(appdir, "usr", "bin")))
    log(f"make_appimage: installed {', '.join(programs)}")


def add_root_files(appdir):
    """AppRun, the desktop file, the icon and .DirIcon at the AppDir's root (AppImage spec)."""
    shutil.copy2(os.path.join(HERE, "AppRun"), os.path.join(appdir, "AppRun"))
    os.chmod(os.path.join(appdir, "AppRun"), 0o755)
    desktop = f"usr/share/applications/{APP_ID}.desktop"
    icon = f"usr/share/icons/hicolor/256x256/apps/{APP_ID}.png"
    for relative in (desktop, icon):
        if not os.path.exists(os.path.join(appdir, relative)):
            raise RuntimeError(f"{relative} is not in the install tree (packaging/CMakeLists.txt installs it)")
    # Links into usr/share, as linuxdeploy makes them: one copy of each.
    os.symlink(desktop, os.path.join(appdir, f"{APP_ID}.desktop"))
    os.symlink(icon, os.path.join(appdir, f"{APP_ID}.png"))
    os.symlink(f"{APP_ID}.png", os.path.join(appdir, ".DirIcon"))


def validate_metadata(appdir):
    run(["desktop-file-validate", os.path.join(appdir, f"{APP_ID}.desktop")])
    run(["appstreamcli", "validate", "--no-net", os.path.join(appdir, "usr", "share", "metainfo",
                                                             f"{APP_ID}.appdata.xml")])
    log("make_appimage: desktop-file-validate and appstreamcli validate: no errors")


def squashfs_image(appdir, image, compression_level):
    if os.path.exists(image):
        os.remove(image)
    command = ["mksquashfs", appdir, image, "-root-owned", "-noappend", "-no-xattrs", "-quiet", "-no-progress",
               "-comp", "zstd", "-Xcompression-level", str(compression_level)]
    # Reproducible: every time stamp from SOURCE_DATE_EPOCH when it is set.
    if os.environ.get("SOURCE_DATE_EPOCH"):
        command += ["-all-time", os.environ["SOURCE_DATE_EPOCH"], "-mkfs-time", os.environ["SOURCE_DATE_EPOCH"]]
    run(command)


def type2_digest_md5(appimage):
    """The AppImage's MD5 with the skipped sections read as zeros (libappimage's
    appimage_type2_digest_md5), and where .digest_md5 is: (digest, offset, size)."""
    found = elf_files.sections(appimage)
    missing = [name for name in DIGEST_SKIPPED_SECTIONS if name not in found]
    if missing:
        raise RuntimeError(f"{appimage}: the runtime has no {', '.join(missing)} section")
    md5 = hashlib.md5()
    position = 0
    with open(appimage, "rb") as f:
        for offset, size in sorted(found[name] for name in DIGEST_SKIPPED_SECTIONS):
            md5.update(f.read(offset - position))
            md5.update(bytes(size))
            f.seek(offset + size)
            position = offset + size
        for chunk in iter(lambda: f.read(1 << 20), b""):
            md5.update(chunk)
    return (md5.digest(), *found[".digest_md5"])


def embed_digest(appimage):
    digest, offset, size = type2_digest_md5(appimage)
    if size < len(digest):
        raise RuntimeError(f"{appimage}: .digest_md5 is {size} bytes, the digest needs {len(digest)}")
    with open(appimage, "r+b") as f:
        f.seek(offset)
        f.write(digest)
    log(f"make_appimage: MD5 digest {digest.hex()} in .digest_md5")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build-dir", required=True, help="a configured and built CMake build directory")
    parser.add_argument("--runtime", required=True, help="the type-2 runtime (target lapsurgie-appimage-runtime)")
    parser.add_argument("--output-dir", required=True, help="where the AppDir and the AppImage go")
    parser.add_argument("--compression-level", type=int, default=15, help="zstd level for mksquashfs (1-22)")
    args = parser.parse_args()

    started = time.monotonic()
    build_dir = os.path.abspath(args.build_dir)
    output_dir = os.path.abspath(args.output_dir)
    version = project_version(build_dir)
    appdir = os.path.join(output_dir, "AppDir")
    appimage = os.path.join(output_dir, f"LapSurgie_Console-{version}-x86_64.AppImage")
    os.makedirs(output_dir, exist_ok=True)

    install_tree(build_dir, appdir)
    deployer = appdir_deploy.Deployer(appdir, os.path.join(HERE, "excludelist"), log)
    deployer.deploy_qt_plugins()
    deployer.deploy_gstreamer()
    deployer.deploy_libraries()
    deployer.set_runpaths()
    deployer.deploy_copyright_files()
    add_root_files(appdir)
    validate_metadata(appdir)

    image = os.path.join(output_dir, "AppDir.squashfs")
    squashfs_image(appdir, image, args.compression_level)
    with open(appimage, "wb") as out:
        for part in (args.runtime, image):
            with open(part, "rb") as f:
                shutil.copyfileobj(f, out)
    os.chmod(appimage, 0o755)
    os.remove(image)
    embed_digest(appimage)
    log(f"make_appimage: {appimage}: {os.path.getsize(appimage) / 1e6:.1f} MB "
        f"(runtime {os.path.getsize(args.runtime)} bytes), built in {time.monotonic() - started:.0f} s")


if __name__ == "__main__":
    try:
        main()
    except RuntimeError as error:
        print(f"make_appimage: {error}", file=sys.stderr)
        sys.exit(1)
