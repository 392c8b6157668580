#!/bin/bash
# CI's fuzz smoke (README.md here): every target once over its corpus, then
# new inputs for 30 s in total split evenly across the targets. Fails on any
# finding (crash, leak, UB report, timeout, OOM); one line per target.
#   tests/fuzz/smoke.sh <fuzz build dir> [total seconds, default 30]
set -u
build=${1:?usage: smoke.sh <fuzz build dir> [total seconds]}
total=${2:-30}
here=$(cd "$(dirname "$0")" && pwd)
bin="$build/tests/fuzz"
# Every corpus and every built target (a built target without a corpus fails).
targets=()
for dir in "$here"/corpus/*/; do targets+=("$(basename "$dir")"); done
for exe in "$bin"/fuzz_*; do
  t=${exe##*/fuzz_}
  case "$t" in make_*) continue ;; esac
  [ -x "$exe" ] && [ ! -d "$here/corpus/$t" ] && targets+=("$t")
done
[ ${#targets[@]} -gt 0 ] || { echo "smoke: no corpora under $here/corpus" >&2; exit 1; }
per=$(( total / ${#targets[@]} )); [ "$per" -ge 1 ] || per=1
work=$(mktemp -d /tmp/lapsurgie-fuzz-smoke.XXXXXX)
trap 'rm -rf "$work"' EXIT
failed=0
for t in "${targets[@]}"; do
  exe="$bin/fuzz_$t"
  if [ ! -x "$exe" ]; then echo "FAIL fuzz_$t: not built ($exe)"; failed=1; continue; fi
  if [ ! -d "$here/corpus/$t" ]; then echo "FAIL fuzz_$t: no corpus ($here/corpus/$t)"; failed=1; continue; fi
  dict=(); [ -f "$here/dict/$t.dict" ] && dict=(-dict="$here/dict/$t.dict")
  common=(-rss_limit_mb=2048 -timeout=10 -artifact_prefix="$work/$t-" -print_final_stats=1)
  # 1. the corpus, each input once (the regression inputs among them).
  if ! "$exe" "${common[@]}" -runs=0 "$here/corpus/$t" > "$work/$t-corpus.log" 2>&1; then
    echo "FAIL fuzz_$t: its corpus"; tail -n 30 "$work/$t-corpus.log"; failed=1; continue
  fi
  inputs=$(ls "$here/corpus/$t" | wc -l)
  # 2. new inputs from a copy of the corpus (the repository's stays as it is).
  cp -r "$here/corpus/$t" "$work/$t-corpus"
  if ! "$exe" "${common[@]}" "${dict[@]}" -max_total_time="$per" "$work/$t-corpus" > "$work/$t-new.log" 2>&1; then
    echo "FAIL fuzz_$t: a finding in ${per} s of new inputs"; tail -n 40 "$work/$t-new.log"; failed=1; continue
  fi
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/$t-new.log")
  cov=$(grep -o 'cov: [0-9]*' "$work/$t-new.log" | tail -n 1)
  echo "ok   fuzz_$t: corpus $inputs inputs; ${per} s new: ${runs:-?} runs, ${cov:-cov: ?}"
done
exit $failed
