"""Makes an installed prefix (AppDir/usr) self-contained, as linuxdeploy and its
Qt and GStreamer plugins would: the Qt plugins the console needs, the GStreamer
plugins its pipelines use and the plugin scanner, then every library any of
them needs (but those on the exclude list), each ELF file's RUNPATH pointing
at usr/lib inside the AppDir."""
import os
import shutil
import subprocess

import elf_files

# Qt plugin directories copied whole, and the platform plugins: xcb (X11),
# wayland (where Qt Wayland is installed), offscreen (headless and CI).
QT_PLUGIN_DIRECTORIES = [
    "xcbglintegrations", "imageformats", "iconengines", "platforminputcontexts",
    "wayland-shell-integration", "wayland-decoration-client", "wayland-graphics-integration-client",
]
QT_PLATFORM_PLUGINS = ["libqxcb.so", "libqoffscreen.so", "libqwayland-egl.so", "libqwayland-generic.so"]
QT_REQUIRED_PLATFORM_PLUGINS = ["libqxcb.so", "libqoffscreen.so"]

# The GStreamer plugins holding the elements the video pipelines use
# (devices/src/video, app/sim; debian-packages.txt names their packages).
GSTREAMER_PLUGINS = {
    "libgstcoreelements.so": "queue, identity, capsfilter, filesrc, filesink, tee",
    "libgstmatroska.so": "matroskamux, matroskademux (recordings: docs/recording.md)",
    "libgstapp.so": "appsrc, appsink",
    "libgstvideoconvertscale.so": "videoconvert",
    "libgstvideotestsrc.so": "videotestsrc",
    "libgstvideo4linux2.so": "v4l2src",
    "libgstudp.so": "udpsrc, udpsink",
    "libgstrtp.so": "rtph264pay, rtph264depay",
    "libgstx264.so": "x264enc",
    "libgstvideoparsersbad.so": "h264parse",
    "libgstlibav.so": "avdec_h264",
    "libgstsrtp.so": "srtpenc, srtpdec (docs/security.md)",
}

# Libraries NSS (under libsrtp2) loads with dlopen, so no NEEDED entry names them.
NSS_DLOPENED_MODULES = ["libsoftokn3.so", "libfreeblpriv3.so"]

HOST_LIBRARY_DIRECTORIES = ["/lib/x86_64-linux-gnu", "/usr/lib/x86_64-linux-gnu", "/lib64", "/usr/lib64",
                            "/lib", "/usr/lib"]


def _query(command):
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0 or not result.stdout.strip():
        raise RuntimeError(f"{' '.join(command)} failed: {result.stderr.strip()}")
    return result.stdout.strip()


def _host_library_cache():
    """soname -> path of the x86-64 libraries ld.so's cache knows."""
    cache = {}
    for line in _query(["/sbin/ldconfig", "-p"]).splitlines()[1:]:
        name, _, rest = line.strip().partition(" (")
        flags, _, path = rest.partition(") => ")
        if "x86-64" in flags and name not in cache:
            cache[name] = path.strip()
    return cache


def _copy(source, target, record=None):
    """Copies a file's content (following links), keeping its permission bits."""
    if record is not None:
        record.append(source)
    os.makedirs(os.path.dirname(target), exist_ok=True)
    shutil.copy2(os.path.realpath(source), target)
    os.chmod(target, os.stat(target).st_mode | 0o200)  # patchelf writes it


class Deployer:
    def __init__(self, appdir, excludelist, log=print):
        self.appdir = appdir
        self.usr = os.path.join(appdir, "usr")
        self.lib = os.path.join(self.usr, "lib")
        self.excluded = elf_files.load_excludelist(excludelist)
        self.log = log
        self.host_cache = _host_library_cache()
        self.bundled = {}  # soname -> host path it came from
        self.left_out = set()
        self.host_sources = []  # every host file copied in, for its package's copyright file

    # --- Qt and GStreamer --------------------------------------------------
    def deploy_qt_plugins(self):
        plugins = _query(["qtpaths6", "--query", "QT_INSTALL_PLUGINS"])
        target = os.path.join(self.usr, "plugins")
        for name in QT_PLATFORM_PLUGINS:
            source = os.path.join(plugins, "platforms", name)
            if os.path.exists(source):
                _copy(source, os.path.join(target, "platforms", name), self.host_sources)
            elif name in QT_REQUIRED_PLATFORM_PLUGINS:
                raise RuntimeError(f"{source}: the Qt platform plugin is missing (install qt6-qpa-plugins)")
        for directory in QT_PLUGIN_DIRECTORIES:
            source = os.path.join(plugins, directory)
            if not os.path.isdir(source):
                self.log(f"make_appimage: no Qt plugins in {source}, left out")
                continue
            for name in sorted(os.listdir(source)):
                if name.endswith(".so"):
                    _copy(os.path.join(source, name), os.path.join(target, directory, name), self.host_sources)
        # qt.conf next to the programs: Qt looks for it in the executable's directory.
        with open(os.path.join(self.usr, "bin", "qt.conf"), "w") as f:
            f.write("[Paths]\nPrefix = ..\nPlugins = plugins\nTranslations = share/qt6/translations\n")

    def deploy_gstreamer(self):
        plugins = _query(["pkg-config", "--variable=pluginsdir", "gstreamer-1.0"])
        scanner_dir = _query(["pkg-config", "--variable=pluginscannerdir", "gstreamer-1.0"])
        for name in GSTREAMER_PLUGINS:
            source = os.path.join(plugins, name)
            if not os.path.exists(source):
                raise RuntimeError(f"{source}: GStreamer plugin missing ({GSTREAMER_PLUGINS[name]}); "
                                   "see packaging/debian-packages.txt")
            _copy(source, os.path.join(self.lib, "gstreamer-1.0", name), self.host_sources)
        _copy(os.path.join(scanner_dir, "gst-plugin-scanner"),
              os.path.join(self.usr, "libexec", "gstreamer-1.0", "gst-plugin-scanner"), self.host_sources)
        # srtpenc/srtpdec use libsrtp2, which uses NSS; NSS dlopens its
        # crypto modules from the directory libnss3 came from (the bundle's).
        host_lib = os.path.dirname(os.path.realpath(self.host_cache.get("libnss3.so", "/usr/lib/x86_64-linux-gnu/libnss3.so")))
        for name in NSS_DLOPENED_MODULES:
            source = os.path.join(host_lib, name)
            if not os.path.exists(source):
                raise RuntimeError(f"{source}: NSS module missing (libnss3), needed by the SRTP plugin")
            _copy(source, os.path.join(self.lib, name), self.host_sources)
        # GIO_MODULE_DIR (AppRun) points here: no host GIO modules.
        os.makedirs(os.path.join(self.lib, "gio", "modules"), exist_ok=True)

    # --- libraries ----------------------------------------------------------
    def _resolve_on_host(self, name, requester_source, requester_info):
        """Where the host's loader would find `name` for the file copied from requester_source."""
        for entry in requester_info.runpath or requester_info.rpath:
            candidate = os.path.join(elf_files.expand_origin(entry, requester_source), name)
            if os.path.exists(candidate):
                return candidate
        if name in self.host_cache:
            return self.host_cache[name]
        for directory in HOST_LIBRARY_DIRECTORIES:
            candidate = os.path.join(directory, name)
            if os.path.exists(candidate):
                return candidate
        return None

    def deploy_libraries(self):
        """Copies into usr/lib every library the AppDir's ELF files need, transitively."""
        sources = {path: path for path in elf_files.elf_files(self.appdir)}
        pending = list(sources)
        while pending:
            path = pending.pop()
            source = sources.get(path, path)
            info = elf_files.dynamic(path)
            for name in info.needed:
                if name in self.excluded:
                    self.left_out.add(name)
                    continue
                target = os.path.join(self.lib, name)
                if os.path.exists(target):
                    continue
                host = self._resolve_on_host(name, source, info)
                if host is None:
                    raise RuntimeError(f"{path} needs {name}, which this machine does not have")
                _copy(host, target, self.host_sources)
                self.bundled[name] = host
                sources[target] = host
                pending.append(target)
        self.log(f"make_appimage: bundled {len(self.bundled)} libraries; left to the host "
                 f"(exclude list): {', '.join(sorted(self.left_out))}")

    def _runpath_for(self, path):
        relative = os.path.relpath(self.lib, os.path.dirname(path))
        return "$ORIGIN" if relative == "." else f"$ORIGIN/{relative}"

    def set_runpaths(self):
        """Every dynamic ELF file finds its libraries in usr/lib, relative to itself."""
        count = 0
        for path in elf_files.elf_files(self.appdir):
            info = elf_files.dynamic(path)
            if not info.needed:
                continue
            result = subprocess.run(["patchelf", "--set-rpath", self._runpath_for(path), path],
                                    capture_output=True, text=True)
            if result.returncode != 0:
                raise RuntimeError(f"patchelf --set-rpath {path}: {result.stderr.strip()}")
            count += 1
        self.log(f"make_appimage: RUNPATH set on {count} ELF files")

    def deploy_copyright_files(self):
        """The Debian copyright file of every package a bundled file came from,
        in usr/share/doc/<package>/copyright (as linuxdeploy does): the
        licences travel with the libraries."""
        packages = set()
        paths = sorted(set(self.host_sources) | {os.path.realpath(p) for p in self.host_sources})
        for start in range(0, len(paths), 200):
            listing = subprocess.run(["dpkg-query", "-S", *paths[start:start + 200]], capture_output=True,
                                     text=True).stdout  # exit 1 for paths no package owns: those are skipped
            for line in listing.splitlines():
                owners, _, _ = line.partition(": ")
                packages.update(owner.split(":")[0].strip() for owner in owners.split(","))
        missing = []
        for package in sorted(packages):
            source = os.path.join("/usr/share/doc", package, "copyright")
            if os.path.exists(source):
                _copy(source, os.path.join(self.usr, "share", "doc", package, "copyright"))
            else:
                missing.append(package)
        if not packages:
            raise RuntimeError("dpkg-query found no package for any bundled file")
        self.log(f"make_appimage: copyright files of {len(packages) - len(missing)} Debian packages"
                 + (f" (none installed for {', '.join(missing)})" if missing else ""))
