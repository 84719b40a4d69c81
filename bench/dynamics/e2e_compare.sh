#!/bin/sh
# End to end on the thesis bed (pipelines/bed_pa12.yaml, III-6.3): 16000 PA12 grains poured
# from a random column and settled (stage 1, 0-19.9 ms), then a 300 um layer rained on the
# settled bed (stage 2, 19.9-40 ms, restarted from stage 1's checkpoint), with slsdem; and
# stage 1 in LAMMPS GRANULAR (lammps_cloud.in: gran/hertz/history at its fixed dt = 4e-8 s)
# from the very same grains, on the other core at the same time.
# Prints each factor separately: throughput (particle-steps per CPU-second, and the share
# of grain-steps taken in free flight), steps (LAMMPS's fixed steps against the adaptive
# sub-steps), the frozen deep bed (grains integrated in stage 2), the CPU time of stage 1,
# and when each code meets slsdem's settle test (kinetic energy per grain below
# settle_energy, mean min(1, |F|/mg) below settle_force_ratio).
# usage: e2e_compare.sh SLSDEM [DT_FRACTION [LMP]]   (needs /usr/bin/python3 with h5py)
set -e
slsdem=${1:?usage: e2e_compare.sh path/to/slsdem [dt_fraction [lmp]]}
slsdem=$(cd "$(dirname "$slsdem")" && pwd)/$(basename "$slsdem") # the jobs run in their own dirs
frac=${2:-0.05}
lmp=${3:-lmp}
here=$(cd "$(dirname "$0")" && pwd)
pipe=$here/../../pipelines/bed_pa12.yaml
work=${TMPDIR:-/tmp}/slsdem_e2e_$$
mkdir -p "$work/s1" "$work/s2"
trap 'rm -rf "$work"' EXIT
metric() { awk -F'\t' -v k="$2" '$1 == k { print $2 }' "$1"; }
cpu() { awk '/ s user$/ { print $(NF - 2) }' "$1"; }
t1=0.0199

have_lmp=0
lsteps=$(awk -v t="$t1" 'BEGIN { printf "%d", t / 4.0e-8 + 0.5 }')
if command -v "$lmp" > /dev/null; then
  have_lmp=1
  mkdir -p "$work/lmp"
  (cd "$work/lmp" && "$slsdem" run "$pipe" --quiet --set run.end_time=1.0e-8 > /dev/null &&
    /usr/bin/python3 "$here/h5_to_lammps.py" bed_pa12.h5 cloud.data 0 2e-3 0 2e-3 0 2e-3 1030 &&
    OMP_NUM_THREADS=1 "$lmp" -nocite -log none -var data cloud.data -var steps "$lsteps" \
      -in "$here/lammps_cloud.in" > lmp.txt 2>&1) &
  lmp_pid=$!
fi
# stage 1 alone (ends before the layer event), with a checkpoint at its end
(cd "$work/s1" && /usr/bin/time -f "%e s wall %U s user" "$slsdem" run "$pipe" --quiet --threads 1 \
  --set run.end_time=$t1 --set modules.dynamics.dem.dt_fraction="$frac" \
  --set outputs.checkpoint.file=ck.h5 --set outputs.checkpoint.every=$t1 \
  --metrics-tsv m.tsv > out.txt 2> time.txt)
s1_steps=$(metric "$work/s1/m.tsv" dynamics.dem.steps)
s1_ps=$(metric "$work/s1/m.tsv" dynamics.dem.particle_steps)
s1_cs=$(metric "$work/s1/m.tsv" dynamics.dem.coasting_steps)
s1_settle=$(metric "$work/s1/m.tsv" dynamics.dem.settle_time)
s1_cpu=$(cpu "$work/s1/time.txt")
echo "slsdem, dt_fraction $frac, one thread:"
awk -v s="$s1_steps" -v p="$s1_ps" -v cs="$s1_cs" -v c="$s1_cpu" -v t="$t1" -v st="${s1_settle:-none}" 'BEGIN {
  printf "  stage 1 (pour, 0-%g ms): %d sub-steps (mean dt %.3g s), %.4g particle-steps (%.1f %% in free flight), %.1f CPU-s, %.3g particle-steps/CPU-s; bed.settled at %s s\n", 1e3 * t, s, t / s, p, 100 * cs / p, c, p / c, st }'
if [ "$have_lmp" = 1 ]; then
  wait "$lmp_pid"
  loop=$(awk '/^Loop time of/ { print $4 }' "$work/lmp/lmp.txt")
  use=$(awk '/% CPU use with/ { sub("%", "", $1); print $1 }' "$work/lmp/lmp.txt")
  [ -n "$loop" ] || { tail -5 "$work/lmp/lmp.txt"; exit 1; }
  # the first thermo line (time, cpu, KE per grain, force ratio) that meets each test
  quiet=$(awk '$1 ~ /^[0-9]+$/ && NF == 5 && $4 < 1e-15 && $2 > 0 { print $2, $3; exit }' "$work/lmp/lmp.txt")
  settled=$(awk '$1 ~ /^[0-9]+$/ && NF == 5 && $4 < 1e-15 && $5 < 0.2 && $2 > 0 { print $2, $3; exit }' "$work/lmp/lmp.txt")
  awk -v l="$loop" -v u="$use" -v ls="$lsteps" -v s="$s1_steps" -v p="$s1_ps" -v c="$s1_cpu" -v q="${quiet:-none}" -v st="${settled:-none}" 'BEGIN {
    lc = l * u / 100; lps = 16000 * ls
    printf "LAMMPS, dt 4e-8 s, one thread: stage 1: %d steps, %.4g particle-steps, %.1f CPU-s (loop %.1f s at %.1f %% CPU), %.3g particle-steps/CPU-s\n", ls, lps, lc, l, u, lps / lc
    printf "  kinetic energy per grain first below 1e-15 J at (t s, CPU s): %s; with the force ratio below 0.2 too: %s\n", q, st
    printf "factors, stage 1: throughput %.2f x (particle-steps/CPU-s), steps %.2f x fewer, particle-steps %.2f x fewer, end to end %.2f x less CPU time\n", (p / c) / (lps / lc), ls / s, lps / p, lc / c }'
else
  echo "LAMMPS ($lmp) not installed: no comparison"
fi
# stage 2: the layer, restarted from stage 1's checkpoint (the metrics carry on)
(cd "$work/s2" && /usr/bin/time -f "%e s wall %U s user" "$slsdem" run "$pipe" --quiet --threads 1 \
  --restart "$work/s1/ck.h5" --set modules.dynamics.dem.dt_fraction="$frac" --metrics-tsv m.tsv \
  > out.txt 2> time.txt)
all_steps=$(metric "$work/s2/m.tsv" dynamics.dem.steps)
all_ps=$(metric "$work/s2/m.tsv" dynamics.dem.particle_steps)
all_cs=$(metric "$work/s2/m.tsv" dynamics.dem.coasting_steps)
s2_cpu=$(cpu "$work/s2/time.txt")
n_end=$(metric "$work/s2/m.tsv" dynamics.dem.particles)
frozen_end=$(metric "$work/s2/m.tsv" dynamics.dem.frozen)
settle2=$(metric "$work/s2/m.tsv" dynamics.dem.settle_time)
awk -v s="$all_steps" -v s1="$s1_steps" -v p="$all_ps" -v p1="$s1_ps" -v cs="$all_cs" -v cs1="$s1_cs" -v c="$s2_cpu" -v n="$n_end" -v f="$frozen_end" -v st="${settle2:-none}" -v t="$t1" 'BEGIN {
  ss = s - s1; ps = p - p1; css = cs - cs1
  printf "  stage 2 (layer, %g-40 ms): %d sub-steps, %.4g particle-steps of %.4g grain-steps (%.1f %% integrated: frozen deep bed; %d of %d frozen at the end; %.1f %% of the integrated in free flight), %.1f CPU-s; settled %s s after the layer\n", 1e3 * t, ss, ps, ss * n, 100 * ps / (ss * n), f, n, 100 * css / ps, c, st }'
