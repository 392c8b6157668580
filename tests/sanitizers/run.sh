#!/usr/bin/env bash
# The sanitizer runs of CI (docs/ci.md): builds in the asan or tsan preset only
# the programs its tests run, then runs those tests.
#   asan  AddressSanitizer + UBSan (and LeakSanitizer): the unit and integration
#         tests, but for the packaging ones (the AppImage is checked in the dev
#         tree; an AppImage of sanitized programs is not what ships)
#   tsan  ThreadSanitizer: the tests that exercise threads (tsan_tests.txt)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."
preset=${1:?usage: run.sh asan|tsan}
here=tests/sanitizers

case "$preset" in
  asan)
    targets=(lapsurgie_core_tests lapsurgie_devices_tests lapsurgie_security_tests
             lapsurgie-console lapsurgie-sim lapsurgie-g1-bridge lapsurgie-kin lapsurgie-replay
             lapsurgie-calib lapsurgie-pki lapsurgie-study lapsurgie-cyclone-peer
             lapsurgie-fastdds-counterpart lapsurgie-g1-peer calib_views_writer lapsurgie-study-writer)
    # Left out (tests/sanitizers/README.md "ASan"): the AppImage tests; the
    # recorded demo, whose arms ASan's slowdown keeps held (no task event in
    # its 30 s); and the foreign-CA handshake, in which Fast DDS 2.9 leaks the
    # peer's certificates inside libcrypto.
    excluded='appimage|^integration\.recording_demo$|SecureLink\.AParticipantOfAForeignCa'
    # The unit tests two at a time (core alone, no DDS), the integration ones
    # one at a time (whole programs against the clock, shared DDS domains).
    parallel=(-j2 -L '^unit$' -LE 'gui|slow' -E "$excluded")
    selection=(-L integration -LE '^unit$|gui|slow' -E "$excluded")
    ;;
  tsan)
    targets=(lapsurgie_core_tests lapsurgie_devices_tests)
    parallel=()
    selection=(-R "$(grep -v '^#' "$here/tsan_tests.txt" | tr -d '\n')")
    ;;
  *)
    echo "run.sh: unknown preset '$preset' (asan or tsan)" >&2
    exit 2
    ;;
esac

cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" --target "${targets[@]}"
if [ ${#parallel[@]} -gt 0 ]; then
  ctest --preset "$preset" --output-on-failure "${parallel[@]}"
fi
ctest --preset "$preset" --output-on-failure "${selection[@]}"
