#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine: installs the Debian packages
# (packaging/setup-debian.sh), configures with the CMake presets, builds, then
#   demo   starts the console demo: lapsurgie-console --demo (the simulator as
#          a child, a scripted peg transfer); offscreen smoke run without a display
#   test   runs every test (dev preset), proves core builds without Qt, then
#          what `sanitizers` runs (CI's run: docs/ci.md)
#   sanitizers  the unit and integration tests under ASan + UBSan, the threaded
#          ones under TSan, every fuzz target over its corpus plus 30 s of new inputs
#   bench  builds the release preset and runs the benchmarks
#   appimage  builds the release preset and from it
#          build/appimage/LapSurgie_Console-<version>-x86_64.AppImage
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

command=${1:-}
shift || true

bash packaging/setup-debian.sh

# ccache across clones (docs/ci.md): paths under this tree are hashed relative
# to it, so a fresh clone in another directory reuses the objects of the last.
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
export CCACHE_MAXSIZE=${CCACHE_MAXSIZE:-30G}

configure_and_build() {
  local preset=$1
  shift
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" "$@"
}

# ASan + UBSan on the unit and integration tests, TSan on the threaded ones,
# and every fuzz target over its corpus plus 30 s of new inputs (docs/ci.md),
# each building only the programs its tests run.
sanitizers() {
  timed bash tests/sanitizers/run.sh asan
  timed bash tests/sanitizers/run.sh tsan
  timed configure_and_build fuzz --target lapsurgie_fuzz
  timed bash tests/fuzz/smoke.sh build/fuzz
}

# A preset's tests: the unit tests two at a time (core alone, each in its
# own process and temporary directory, no DDS), then the others one at a time (they
# run whole programs against the clock and share DDS domains). docs/ci.md.
run_tests() {
  local preset=$1
  shift
  timed ctest --preset "$preset" --output-on-failure -j2 -L '^unit$' "$@"
  timed ctest --preset "$preset" --output-on-failure -LE '^unit$' "$@"
}

# Runs a step and says how long it took (CI's time budget: docs/ci.md).
timed() {
  local started=$SECONDS
  "$@"
  echo "dev.sh: '$*' took $((SECONDS - started)) s"
}

case "$command" in
  demo)
    configure_and_build dev --target lapsurgie-console lapsurgie-sim
    if [ -z "${DISPLAY:-}" ] && [ -z "${WAYLAND_DISPLAY:-}" ] && [ -z "${QT_QPA_PLATFORM:-}" ]; then
      echo "dev.sh: no display (DISPLAY and WAYLAND_DISPLAY unset): running the console demo" \
           "offscreen for 10 s as a smoke run. Run it under X/Wayland (or xvfb-run) to see it."
      exec env QT_QPA_PLATFORM=offscreen build/dev/app/console/lapsurgie-console --demo --quit-after 10 "$@"
    fi
    exec build/dev/app/console/lapsurgie-console --demo "$@"
    ;;
  test)
    timed configure_and_build dev
    run_tests dev "$@"
    # core and tests/core alone, with Qt, Fast DDS and GStreamer disabled.
    timed configure_and_build core-only
    run_tests core-only
    timed sanitizers
    ;;
  sanitizers)
    timed sanitizers
    ;;
  bench)
    configure_and_build release --target bench_kinematics bench_teleop bench_gui_plots bench_video_replay \
      bench_g1_ik lapsurgie-kin lapsurgie-sim lapsurgie-console lapsurgie-cyclone-peer lapsurgie-g1-bridge \
      lapsurgie-calib bench_recorder
    build/release/bench/bench_kinematics --benchmark_min_time=1 "$@"
    /usr/bin/python3 bench/compare_scipy.py --kin build/release/app/lapsurgie-kin \
      --profile resources/instruments/artisential-fenestrated.json
    # The G1 arm IK: per-arm solve times at 500 Hz, then side by side with SciPy.
    build/release/bench/bench_g1_ik
    /usr/bin/python3 bench/compare_g1_ik.py --kin build/release/app/lapsurgie-kin
    build/release/bench/bench_teleop cycle
    build/release/bench/bench_teleop loop --seconds 60 --rate 1000
    build/release/bench/bench_teleop loop --seconds 60 --rate 500
    # The session recorder's writer thread at 1 kHz (goal: <= 5 % of a core).
    build/release/bench/bench_recorder --seconds 20
    /usr/bin/python3 bench/end_to_end_latency.py --build build/release --rate 1000 --samples 10000
    # Through lapsurgie-g1-bridge to the simulated G1: servo_cp -> rt/arm_sdk and master -> rt/arm_sdk.
    /usr/bin/python3 bench/g1_latency.py --build build/release --rate 500 --seconds 30
    # The GUI thread's share of a core at 1 kHz telemetry: the plots alone, then
    # the whole demo window (offscreen raster painting).
    QT_QPA_PLATFORM=offscreen build/release/bench/bench_gui_plots 20
    QT_QPA_PLATFORM=offscreen XDG_CONFIG_HOME=$(mktemp -d) build/release/app/console/lapsurgie-console \
      --demo --loop-rate 1000 --quit-after 60 --report /tmp/lapsurgie-gui-bench.json
    # The stereo video path, 60 s each under Xvfb with Mesa's OpenGL: a replayed
    # pre-encoded stream (the console's own latency) and the live simulator.
    /usr/bin/python3 bench/video_latency.py --build build/release --seconds 60
    # The soak (bench/README.md "Soak"): the whole system for 10 min with
    # faults injected on a schedule, beside cyclictest's timer floor.
    /usr/bin/python3 bench/soak.py --build build/release --minutes 10
    ;;
  appimage)
    configure_and_build release --target lapsurgie-console lapsurgie-sim lapsurgie-kin lapsurgie-calib \
      lapsurgie-replay lapsurgie-g1-bridge lapsurgie-pki lapsurgie-study lapsurgie-icon lapsurgie-appimage-runtime
    /usr/bin/python3 packaging/appimage/make_appimage.py --build-dir build/release \
      --runtime build/release/packaging/appimage/runtime-x86_64 --output-dir build/appimage "$@"
    ;;
  *)
    echo "usage: bash packaging/dev.sh demo|test|sanitizers|bench|appimage [extra arguments]" >&2
    exit 2
    ;;
esac
