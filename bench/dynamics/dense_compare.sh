#!/bin/sh
# Per-step cost of the two codes on the very same bed: a checkpoint of the thesis
# bed (pipelines/bed_pa12.yaml) continued by slsdem, and the same grains
# (positions, radii, velocities, spins; checkpoint_to_lammps.py) continued by
# LAMMPS GRANULAR (lammps_dense.in), one thread each, run alternately.
# slsdem: the difference of a run of about STEPS and of about 2 STEPS sub-steps
# (the start-up, the checkpoint read and the first steps cancel); LAMMPS: the
# second of two runs of STEPS steps. Prints particle-steps per CPU-second
# (slsdem counts the grains it integrates: frozen grains are not; also per
# grain-step of all grains), the medians over REPS and the ratio.
# A checkpoint of the bed as it rings down (19.9 ms, ~400 CPU-s):
#   slsdem run pipelines/bed_pa12.yaml --set run.end_time=0.0199 \
#     --set modules.dynamics.dem.dt_fraction=0.05 \
#     --set outputs.checkpoint.file=ck.h5 --set outputs.checkpoint.every=0.0199
# usage: dense_compare.sh SLSDEM CHECKPOINT [STEPS [REPS [DT_FRACTION [LMP]]]]
#        (needs /usr/bin/python3 with h5py; LMP "none": slsdem only; DENSE_SET: more
#        --set options for slsdem, e.g. "modules.dynamics.dem.freeze_interval=1000000000"
#        keeps the frozen set of the checkpoint; DENSE_THREADS=N: N threads for slsdem and N
#        MPI ranks for LAMMPS (mpirun), rates per wall-second instead of per CPU-second)
set -eu
slsdem=${1:?usage: dense_compare.sh path/to/slsdem CHECKPOINT [steps [reps [dt_fraction [lmp]]]]}
case $slsdem in # the runs start in a scratch folder
*/*) slsdem=$(cd "$(dirname "$slsdem")" && pwd)/$(basename "$slsdem") ;;
esac
ck=$(cd "$(dirname "${2:?checkpoint}")" && pwd)/$(basename "$2")
steps=${3:-1000}
reps=${4:-3}
frac=${5:-0.05}
lmp=${6:-lmp}
here=$(cd "$(dirname "$0")" && pwd)
pipe=$here/../../pipelines/bed_pa12.yaml
work=${TMPDIR:-/tmp}/slsdem_dense_$$
mkdir -p "$work"
trap 'rm -rf "$work"' EXIT
metric() { awk -F'\t' -v k="$2" '$1 == k { print $2 }' "$1"; }
. "$here/median.sh"
t0=$(/usr/bin/python3 -c 'import sys, h5py
print(repr(float(h5py.File(sys.argv[1], "r").attrs["time"])))' "$ck")
grains=$(/usr/bin/python3 -c 'import sys, h5py
print(h5py.File(sys.argv[1], "r")["particles/radius"].shape[1])' "$ck")
# the sub-steps of slsdem are adaptive: aim at STEPS of LAMMPS's 4e-8 s
t_a=$(awk -v t="$t0" -v s="$steps" 'BEGIN { printf "%.17g", t + s * 4.0e-8 }')
t_b=$(awk -v t="$t0" -v s="$steps" 'BEGIN { printf "%.17g", t + 2 * s * 4.0e-8 }')
extra=""
threads=${DENSE_THREADS:-1}
case $threads in
'' | *[!0-9]* | 0) echo "dense_compare.sh: DENSE_THREADS must be a positive integer, not '$threads'" >&2; exit 2 ;;
esac
unit="CPU-s"
[ "$threads" -gt 1 ] && unit="wall-s"
for kv in ${DENSE_SET:-}; do
  extra="$extra --set $kv"
done
ours_run() { # end_time tag
  # shellcheck disable=SC2086 # extra: one word per option
  (cd "$work" && /usr/bin/python3 "$here/rusage.py" "time_$2.txt" "$slsdem" run "$pipe" --quiet \
    --threads "$threads" --restart "$ck" --set run.end_time="$1" --set modules.dynamics.dem.dt_fraction="$frac" \
    $extra --set outputs.file="out_$2.h5" --metrics-tsv "m_$2.tsv" > /dev/null)
  if [ "$threads" -gt 1 ]; then awk '{ print $3 }' "$work/time_$2.txt"; else awk '{ print $1 + $2 }' "$work/time_$2.txt"; fi
}
have_lmp=0
if command -v "$lmp" > /dev/null; then
  have_lmp=1
  /usr/bin/python3 "$here/checkpoint_to_lammps.py" "$ck" "$work/bed.data" 0 2e-3 0 2e-3 0 2e-3 1030
fi
ours_rates=""
ours_grain_rates=""
lmp_rates=""
rep=1
while [ "$rep" -le "$reps" ]; do
  ca=$(ours_run "$t_a" a)
  cb=$(ours_run "$t_b" b)
  if [ "$(metric "$work/m_a.tsv" dynamics.dem.particles)" != "$(metric "$work/m_b.tsv" dynamics.dem.particles)" ]; then
    echo "dense_compare.sh: the grains changed between $t_a and $t_b s (a layer was inserted): use fewer steps" >&2
    exit 1
  fi
  ds=$(($(metric "$work/m_b.tsv" dynamics.dem.steps) - $(metric "$work/m_a.tsv" dynamics.dem.steps)))
  dps=$(($(metric "$work/m_b.tsv" dynamics.dem.particle_steps) - $(metric "$work/m_a.tsv" dynamics.dem.particle_steps)))
  r=$(awk -v p="$dps" -v a="$ca" -v b="$cb" 'BEGIN { printf "%.4g", p / (b - a) }')
  rg=$(awk -v s="$ds" -v n="$grains" -v a="$ca" -v b="$cb" 'BEGIN { printf "%.4g", s * n / (b - a) }')
  echo "slsdem  rep $rep: $ds sub-steps, $dps particle-steps in $(awk -v a="$ca" -v b="$cb" 'BEGIN { printf "%.3g", b - a }') $unit: $r per $unit ($rg per grain-step)"
  ours_rates="$ours_rates $r"
  ours_grain_rates="$ours_grain_rates $rg"
  if [ "$have_lmp" = 1 ]; then
    if [ "$threads" -gt 1 ]; then
      out=$(cd "$work" && OMP_NUM_THREADS=1 mpirun --allow-run-as-root -np "$threads" "$lmp" -nocite \
        -log none -var data bed.data -var steps "$steps" -var here "$here" -in "$here/lammps_dense.in" 2>&1)
    else
      out=$(cd "$work" && OMP_NUM_THREADS=1 "$lmp" -nocite -log none -var data bed.data \
        -var steps "$steps" -var here "$here" -in "$here/lammps_dense.in" 2>&1)
    fi
    loop=$(printf '%s\n' "$out" | awk '/^Loop time of/ { l = $4 } END { print l }')
    atoms=$(printf '%s\n' "$out" | awk '/^Loop time of/ { a = $(NF - 1) } END { print a }')
    use=$(printf '%s\n' "$out" | awk '/% CPU use/ { u = $1 } END { print u }')
    [ -z "$loop" ] && { printf '%s\n' "$out" | tail -5; exit 1; }
    if [ "$threads" -gt 1 ]; then use=100; fi # per wall-second: the loop time as it is
    lr=$(awk -v l="$loop" -v u="${use:-100}" -v s="$steps" -v n="$atoms" 'BEGIN { printf "%.4g", s * n / (l * u / 100) }')
    echo "LAMMPS  rep $rep: $steps steps of $atoms atoms in $loop s at ${use:-100} % CPU (MPI ranks: $threads): $lr per $unit"
    lmp_rates="$lmp_rates $lr"
  fi
  rep=$((rep + 1))
done
om=$(echo "$ours_rates" | median)
ogm=$(echo "$ours_grain_rates" | median)
echo "slsdem median (threads: $threads): $om particle-steps per $unit ($ogm per grain-step of all $grains grains), bed at t = $t0 s"
if [ "$have_lmp" = 1 ]; then
  lm=$(echo "$lmp_rates" | median)
  echo "LAMMPS median (MPI ranks: $threads): $lm particle-steps per $unit"
  echo "ratio slsdem / LAMMPS: $(awk -v a="$om" -v b="$lm" 'BEGIN { printf "%.2f", a / b }') (integrated grains), $(awk -v a="$ogm" -v b="$lm" 'BEGIN { printf "%.2f", a / b }') (all grains)"
fi
