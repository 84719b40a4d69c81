#!/bin/sh
# End to end on the thesis bed (pipelines/bed_pa12.yaml, III-6.3): 16000 PA12 grains poured
# from a random column and settled (stage 1, 0-20 ms), then a 300 um layer rained on the
# settled bed (stage 2, 20-40 ms), with slsdem; and stage 1 in LAMMPS GRANULAR
# (lammps_cloud.in: gran/hertz/history at its fixed dt = 4e-8 s) from the very same grains.
# Prints each factor separately: throughput (particle-steps per CPU-second), steps (LAMMPS's
# fixed steps against the adaptive sub-steps), the frozen deep bed (grains integrated in
# stage 2), and the end-to-end CPU time of stage 1.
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

# LAMMPS (stage 1 from the same grains) runs on the second core while slsdem runs its two
# jobs on the first: each is timed in CPU seconds of its own
have_lmp=0
lsteps=$(awk 'BEGIN { printf "%d", 0.0199 / 4.0e-8 + 0.5 }')
if command -v "$lmp" > /dev/null; then
  have_lmp=1
  mkdir -p "$work/lmp"
  (cd "$work/lmp" && "$slsdem" run "$pipe" --quiet --set run.end_time=1.0e-8 > /dev/null &&
    /usr/bin/python3 "$here/h5_to_lammps.py" bed_pa12.h5 cloud.data 0 2e-3 0 2e-3 0 2e-3 1030 &&
    OMP_NUM_THREADS=1 "$lmp" -nocite -log none -var data cloud.data -var steps "$lsteps" \
      -in "$here/lammps_cloud.in" > lmp.txt 2>&1) &
  lmp_pid=$!
fi
# stage 1 alone (ends before the layer event)
(cd "$work/s1" && /usr/bin/time -f "%e s wall %U s user" "$slsdem" run "$pipe" --quiet --threads 1 \
  --set run.end_time=0.0199 --set modules.dynamics.dem.dt_fraction="$frac" \
  --metrics-tsv m.tsv > out.txt 2> time.txt)
s1_steps=$(metric "$work/s1/m.tsv" dynamics.dem.steps)
s1_ps=$(metric "$work/s1/m.tsv" dynamics.dem.particle_steps)
s1_cpu=$(cpu "$work/s1/time.txt")
echo "slsdem, dt_fraction $frac, one thread:"
awk -v s="$s1_steps" -v p="$s1_ps" -v c="$s1_cpu" 'BEGIN {
  printf "  stage 1 (pour, 0-20 ms): %d sub-steps (mean dt %.3g s), %.4g particle-steps, %.1f CPU-s, %.3g particle-steps/CPU-s\n", s, 0.0199 / s, p, c, p / c }'
if [ "$have_lmp" = 1 ]; then
  wait "$lmp_pid"
loop=$(awk '/^Loop time of/ { print $4 }' "$work/lmp/lmp.txt")
use=$(awk '/% CPU use with/ { sub("%", "", $1); print $1 }' "$work/lmp/lmp.txt")
[ -n "$loop" ] || { tail -5 "$work/lmp/lmp.txt"; exit 1; }
awk -v l="$loop" -v u="$use" -v ls="$lsteps" -v s="$s1_steps" -v p="$s1_ps" -v c="$s1_cpu" 'BEGIN {
  lc = l * u / 100; lps = 16000 * ls
  printf "LAMMPS, dt 4e-8 s, one thread: stage 1: %d steps, %.4g particle-steps, %.1f CPU-s (loop %.1f s at %.1f %% CPU), %.3g particle-steps/CPU-s\n", ls, lps, lc, l, u, lps / lc
  printf "factors, stage 1: throughput %.2f x (particle-steps/CPU-s), steps %.2f x fewer, particle-steps %.2f x fewer, end to end %.2f x less CPU time\n", (p / c) / (lps / lc), ls / s, lps / p, lc / c }'
else
  echo "LAMMPS ($lmp) not installed: no comparison"
fi
# stage 2: the whole pipeline (stage 1 again, then the layer)
(cd "$work/s2" && /usr/bin/time -f "%e s wall %U s user" "$slsdem" run "$pipe" --quiet --threads 1 \
  --set modules.dynamics.dem.dt_fraction="$frac" --metrics-tsv m.tsv > out.txt 2> time.txt)
all_steps=$(metric "$work/s2/m.tsv" dynamics.dem.steps)
all_ps=$(metric "$work/s2/m.tsv" dynamics.dem.particle_steps)
all_cpu=$(cpu "$work/s2/time.txt")
n_end=$(metric "$work/s2/m.tsv" dynamics.dem.particles)
frozen_end=$(metric "$work/s2/m.tsv" dynamics.dem.frozen)
awk -v s="$all_steps" -v s1="$s1_steps" -v p="$all_ps" -v p1="$s1_ps" -v c="$all_cpu" -v c1="$s1_cpu" -v n="$n_end" -v f="$frozen_end" 'BEGIN {
  st = s - s1; ps = p - p1
  printf "  stage 2 (layer, 20-40 ms): %d sub-steps, %.4g particle-steps of %.4g grain-steps (%.1f %% integrated: frozen deep bed; %d of %d frozen at the end), %.1f CPU-s\n", st, ps, st * n, 100 * ps / (st * n), f, n, c - c1 }'
