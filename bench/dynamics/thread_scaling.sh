#!/bin/sh
# How two threads scale on this machine, and why: a window of the thesis bed
# (pipelines/bed_pa12.yaml) continued from a checkpoint on one thread pinned to
# CPU 0, on one thread pinned to CPU 1 and on two threads, next to the round
# trip of a cache line between CPUs 0 and 1 (bench_machine pairs), ROUNDS
# times in turn. Prints one line per round: the round trip (ns), the three
# wall times (s) and the speed-up of two threads over the faster single
# CPU, then the medians. A cloud machine's second CPU can change from one
# minute to the next; only figures taken together compare.
# A checkpoint of the landing bed (8 ms, ~60 CPU-s):
#   slsdem run pipelines/bed_pa12.yaml --set run.end_time=0.008 \
#     --set modules.dynamics.dem.dt_fraction=0.05 \
#     --set outputs.checkpoint.file=ck8.h5 --set outputs.checkpoint.every=0.008
# usage: thread_scaling.sh SLSDEM BENCH_MACHINE CHECKPOINT END_TIME [ROUNDS [DT_FRACTION]]
#        (Linux with taskset; two CPUs or more)
set -eu
usage="usage: thread_scaling.sh path/to/slsdem path/to/bench_machine CHECKPOINT END_TIME [rounds [dt_fraction]]"
slsdem=${1:?$usage}
probe=${2:?$usage}
ck=${3:?$usage}
end=${4:?$usage}
rounds=${5:-3}
frac=${6:-0.05}
here=$(cd "$(dirname "$0")" && pwd)
pipe=$here/../../pipelines/bed_pa12.yaml
work=${TMPDIR:-/tmp}/slsdem_threads_$$
mkdir -p "$work"
trap 'rm -rf "$work"' EXIT
. "$here/median.sh"
# wall seconds of one run: $1 the taskset prefix (or empty), $2 threads
window() {
  t0=$(date +%s.%N)
  $1 "$slsdem" run "$pipe" --threads "$2" --restart "$ck" --set run.end_time="$end" \
    --set modules.dynamics.dem.dt_fraction="$frac" --set outputs.file="$work/out.h5" \
    >"$work/log" 2>&1 || { cat "$work/log" >&2; exit 1; }
  t1=$(date +%s.%N)
  echo "$t0 $t1" | awk '{ printf "%.2f", $2 - $1 }'
}
printf '%-6s %14s %10s %10s %10s %9s\n' round round_trip_ns cpu0_1T_s cpu1_1T_s 2T_s speedup
all_rt="" all_a="" all_b="" all_c="" all_s=""
r=1
while [ "$r" -le "$rounds" ]; do
  rt=$("$probe" 1 pairs | awk '$1 == "0-1" { print $2 }')
  a=$(window "taskset -c 0" 1)
  b=$(window "taskset -c 1" 1)
  c=$(window "" 2)
  s=$(echo "$a $b $c" | awk '{ f = $1 < $2 ? $1 : $2; printf "%.2f", f / $3 }')
  printf '%-6s %14s %10s %10s %10s %9s\n' "$r" "$rt" "$a" "$b" "$c" "$s"
  all_rt="$all_rt $rt" all_a="$all_a $a" all_b="$all_b $b" all_c="$all_c $c" all_s="$all_s $s"
  r=$((r + 1))
done
printf '%-6s %14s %10s %10s %10s %9s\n' median "$(echo "$all_rt" | median)" "$(echo "$all_a" | median)" \
  "$(echo "$all_b" | median)" "$(echo "$all_c" | median)" "$(echo "$all_s" | median)"
