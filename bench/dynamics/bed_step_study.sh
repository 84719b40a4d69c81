#!/bin/sh
# The thesis bed's pour (pipelines/bed_pa12.yaml, 0 to END s) at several step fractions:
# what the contact step buys. For each dt_fraction F, one run on one thread, then
# bed_state.py on its final checkpoint. Prints one row per run: sub-steps, CPU-s, bulk
# packing fraction (more than 3 diameters from floor and surface), contacts per grain, the
# median speed, and the median net force over the weight (how much the bed still rings).
# The pour is chaotic: the spread between seeds at one fraction (SEEDS, e.g. "1 2") is the
# noise any difference between fractions must exceed.
# usage: bed_step_study.sh SLSDEM END "F1 F2 ..." [SEEDS]   (needs /usr/bin/python3 with h5py)
# STUDY_KEEP=DIR keeps each run's checkpoint as DIR/ck_F_sSEED.h5; STUDY_SET="K=V ..." adds
# --set options to every run (e.g. "run.skin=1.25e-6").
set -eu
slsdem=${1:?usage: bed_step_study.sh path/to/slsdem END "F1 F2 ..." [SEEDS]}
case $slsdem in # the runs start in a scratch folder
*/*) slsdem=$(cd "$(dirname "$slsdem")" && pwd)/$(basename "$slsdem") ;;
esac
t_end=${2:?end time, s}
fractions=${3:?step fractions}
seeds=${4:-1}
here=$(cd "$(dirname "$0")" && pwd)
pipe=$here/../../pipelines/bed_pa12.yaml
work=${TMPDIR:-/tmp}/slsdem_step_study_$$
mkdir -p "$work"
trap 'rm -rf "$work"' EXIT
extra=""
for kv in ${STUDY_SET:-}; do extra="$extra --set $kv"; done
metric() { awk -F'\t' -v k="$2" '$1 == k { print $2 }' "$1"; }
printf "%-11s %-5s %10s %9s %9s %9s %11s %12s\n" dt_fraction seed sub-steps CPU-s phi_bulk \
  contacts speed_med force_med
for f in $fractions; do
  for seed in $seeds; do
    d=$work/f${f}_s$seed
    mkdir -p "$d"
    (cd "$d" && /usr/bin/time -f "%U" -o time.txt "$slsdem" run "$pipe" --quiet --threads 1 \
      --set run.end_time="$t_end" --set run.seed="$seed" \
      --set modules.dynamics.dem.dt_fraction="$f" --set outputs.file=o.h5 \
      --set outputs.checkpoint.file=ck.h5 --set outputs.checkpoint.every="$t_end" \
      $extra --metrics-tsv m.tsv > out.txt)
    state=$(/usr/bin/python3 "$here/bed_state.py" --row "$d/ck.h5" 2e-3 2e-3)
    awk -v f="$f" -v s="$seed" -v steps="$(metric "$d/m.tsv" dynamics.dem.steps)" \
      -v cpu="$(cat "$d/time.txt")" -v st="$state" 'BEGIN {
      split(st, b, " ") # phi, contacts, speed, force, overlaps
      printf "%-11s %-5s %10d %9.1f %9s %9s %11s %12s\n", f, s, steps, cpu, b[1], b[2], b[3], b[4] }'
    if [ -n "${STUDY_KEEP:-}" ]; then
      mkdir -p "$STUDY_KEEP"
      cp "$d/ck.h5" "$STUDY_KEEP/ck_${f}_s$seed.h5"
    fi
  done
done
