#!/bin/sh
# Two builds of slsdem on the same window of the thesis bed (pipelines/bed_pa12.yaml),
# continued from a checkpoint, run in turn ROUNDS times: A, B, A, B, ... This machine's
# speed drifts by up to 30 % within minutes, so only runs made one after the other
# compare. Prints each run's user, system and wall seconds and the sub-steps the run
# ended on (metric dynamics.dem.steps: the two builds took the same steps when these
# agree), then the median user seconds of each build and their ratio B / A. Each run
# includes the start-up and the checkpoint read (about 0.15 s).
# A checkpoint of the bed as it rings down (19.9 ms, ~300 CPU-s):
#   slsdem run pipelines/bed_pa12.yaml --set run.end_time=0.0199 \
#     --set modules.dynamics.dem.dt_fraction=0.05 \
#     --set outputs.checkpoint.file=ck.h5 --set outputs.checkpoint.every=0.0199
# usage: window_ab.sh SLSDEM_A SLSDEM_B CHECKPOINT END_TIME [ROUNDS [THREADS]]
#        (AB_MODULES_A, AB_MODULES_B: module folders for SLSDEM_MODULE_PATH, to compare
#        two builds of the modules under one program; AB_SET: more --set options for both,
#        e.g. "modules.dynamics.dem.simd=avx2"; AB_CPU: the first CPU to pin the runs to,
#        0 by default, "none" not to pin; DT_FRACTION: 0.05 by default)
set -eu
usage="usage: window_ab.sh SLSDEM_A SLSDEM_B CHECKPOINT END_TIME [ROUNDS [THREADS]]"
[ $# -ge 4 ] || {
  echo "$usage" >&2
  exit 2
}
abspath() { # the runs start in a scratch folder
  d=$(cd "$(dirname "$1")" 2>/dev/null && pwd) || d=$(dirname "$1")
  echo "${d%/}/$(basename "$1")"
}
program() { # a program named without a folder is looked up on PATH
  case $1 in
  */*) abspath "$1" ;;
  *) command -v "$1" || echo "$1" ;;
  esac
}
prog_a=$(program "$1")
prog_b=$(program "$2")
ck=$(abspath "$3")
end=$4
rounds=${5:-5}
threads=${6:-1}
frac=${DT_FRACTION:-0.05}
cpu=${AB_CPU:-0}
for f in "$prog_a" "$prog_b" "$ck"; do
  [ -e "$f" ] || {
    echo "window_ab.sh: $f: no such file" >&2
    exit 2
  }
done
here=$(cd "$(dirname "$0")" && pwd)
pipe=$here/../../pipelines/bed_pa12.yaml
work=${TMPDIR:-/tmp}/slsdem_window_ab_$$
mkdir -p "$work"
trap 'rm -rf "$work"' EXIT
. "$here/median.sh"
pin=""
if [ "$cpu" != none ]; then
  last=$((cpu + threads - 1))
  pin="taskset -c $cpu-$last"
fi
sets=""
for s in ${AB_SET:-}; do
  sets="$sets --set $s"
done

run_one() { # LABEL PROGRAM MODULES
  label=$1
  if [ -n "$3" ]; then
    export SLSDEM_MODULE_PATH="$3"
  else
    unset SLSDEM_MODULE_PATH
  fi
  # shellcheck disable=SC2086 # $pin and $sets are lists of words
  (cd "$work" && /usr/bin/python3 "$here/rusage.py" "$work/t" $pin "$2" run "$pipe" --quiet \
    --threads "$threads" --restart "$ck" --set run.end_time="$end" \
    --set modules.dynamics.dem.dt_fraction="$frac" --set outputs.file="$work/o.h5" \
    --metrics-tsv "$work/m.tsv" $sets >/dev/null)
  steps=$(awk -F'\t' '$1 == "dynamics.dem.steps" { print $2 }' "$work/m.tsv")
  set -- $(cat "$work/t")
  echo "$label user $1 s, sys $2 s, wall $3 s, $steps sub-steps"
  echo "$1" >>"$work/user_$label"
  echo "$steps" >>"$work/steps_$label"
  rm -f "$work"/o.h5* "$work/m.tsv"
}

echo "A: $prog_a${AB_MODULES_A:+ (modules $AB_MODULES_A)}"
echo "B: $prog_b${AB_MODULES_B:+ (modules $AB_MODULES_B)}"
echo "window: $ck to $end s, $threads thread(s), dt_fraction $frac${AB_SET:+, $AB_SET}"
r=0
while [ "$r" -lt "$rounds" ]; do
  run_one A "$prog_a" "${AB_MODULES_A:-}"
  run_one B "$prog_b" "${AB_MODULES_B:-}"
  r=$((r + 1))
done
ma=$(median <"$work/user_A")
mb=$(median <"$work/user_B")
echo "median user seconds: A $ma, B $mb; B / A $(awk -v a="$ma" -v b="$mb" 'BEGIN { printf "%.3f", b / a }')"
if [ "$(sort -u "$work/steps_A" "$work/steps_B" | wc -l)" -ne 1 ]; then
  echo "note: the runs ended on different sub-step counts (the builds do not step alike)"
fi
