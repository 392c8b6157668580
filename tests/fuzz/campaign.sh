#!/bin/bash
# One target's campaign (README.md "Campaigns"): RUNS executions from a copy
# of its corpus with its dictionary, single job, niced; prints the final
# stats line for the table. New inputs stay in the copy (merge back by hand).
#   tests/fuzz/campaign.sh <fuzz build dir> <target> [runs, default 1000000] [work dir]
# MAX_TOTAL_TIME=<s> in the environment also stops it after that many seconds.
set -u
build=${1:?usage: campaign.sh <fuzz build dir> <target> [runs] [work dir]}
t=${2:?target (a directory of corpus/)}
runs=${3:-1000000}
here=$(cd "$(dirname "$0")" && pwd)
work=${4:-/tmp/lapsurgie-fuzz-campaign/$t}
mkdir -p "$work/corpus" "$work/artifacts"
cp -n "$here/corpus/$t"/* "$work/corpus/" 2>/dev/null
dict=(); [ -f "$here/dict/$t.dict" ] && dict=(-dict="$here/dict/$t.dict")
start=$(date +%s)
limit=(); [ -n "${MAX_TOTAL_TIME:-}" ] && limit=(-max_total_time="$MAX_TOTAL_TIME")
nice -n 10 "$build/tests/fuzz/fuzz_$t" -runs="$runs" "${limit[@]}" "${dict[@]}" -rss_limit_mb=2048 -timeout=10 \
  -artifact_prefix="$work/artifacts/" -print_final_stats=1 "$work/corpus" > "$work/log" 2>&1
rc=$?
end=$(date +%s)
done_line=$(grep -E '^#[0-9]+\s+DONE' "$work/log" | tail -n 1)
execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log")
speed=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$work/log")
echo "$t rc=$rc execs=${execs:-?} exec/s=${speed:-?} seconds=$((end - start)) ${done_line:-$(tail -n 1 "$work/log")}"
ls "$work/artifacts"
