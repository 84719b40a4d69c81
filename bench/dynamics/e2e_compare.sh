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
# settle_energy, mean min(1, |F|/mg) below settle_force_ratio). Stage 2 in LAMMPS starts from
# slsdem's grains 10 us after the layer's insertion (E2E_LAMMPS_FROM, s; LAMMPS has no
# deposit; the springs are not carried over), at the same time as slsdem's stage 2 on the
# other core; then the whole layer of both codes.
# usage: e2e_compare.sh SLSDEM [DT_FRACTION [LMP]]   (needs /usr/bin/python3 with h5py)
# E2E_KEEP=DIR keeps stage 1's checkpoint (ck1.h5, at its end) and stage 2's outputs there.
# E2E_STAGE2_ONLY=CK runs stage 2 only (both codes), from CK, a checkpoint of stage 1's end.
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
ck_time() { # the time of a checkpoint, s
  /usr/bin/python3 -c 'import sys, h5py
print(repr(float(h5py.File(sys.argv[1], "r").attrs["time"])))' "$1"
}
stage1_metrics() {
  s1_steps=$(metric "$work/s1/m.tsv" dynamics.dem.steps)
  s1_ps=$(metric "$work/s1/m.tsv" dynamics.dem.particle_steps)
  s1_cs=$(metric "$work/s1/m.tsv" dynamics.dem.coasting_steps)
}
t1=${E2E_STAGE1:-0.0199} # s: the end of stage 1 (E2E_STAGE1 and E2E_END shorten a smoke run)
t_end=${E2E_END:-0.04}
t_lmp2=${E2E_LAMMPS_FROM:-0.02001}
ck_given=${E2E_STAGE2_ONLY:-}
if [ -n "$ck_given" ]; then
  ck_given=$(cd "$(dirname "$ck_given")" && pwd)/$(basename "$ck_given")
  t1=$(ck_time "$ck_given")
fi

have_lmp=0
command -v "$lmp" > /dev/null && have_lmp=1
lsteps=$(awk -v t="$t1" 'BEGIN { printf "%d", t / 4.0e-8 + 0.5 }')
if [ -n "$ck_given" ]; then
  # stage 1's metrics, from a run that ends where the checkpoint is
  (cd "$work/s1" && "$slsdem" run "$pipe" --quiet --threads 1 --restart "$ck_given" \
    --set run.end_time="$t1" --set modules.dynamics.dem.dt_fraction="$frac" --metrics-tsv m.tsv > out.txt)
  ck1=$ck_given
  echo "slsdem, dt_fraction $frac, one thread: stage 1 not run (stage 2 from $(basename "$ck_given"), t = $t1 s)"
else
ck1=$work/s1/ck.h5
if [ "$have_lmp" = 1 ]; then
  mkdir -p "$work/lmp"
  (cd "$work/lmp" && "$slsdem" run "$pipe" --quiet --set run.end_time=1.0e-8 > /dev/null &&
    /usr/bin/python3 "$here/h5_to_lammps.py" bed_pa12.h5 cloud.data 0 2e-3 0 2e-3 0 2e-3 1030 &&
    OMP_NUM_THREADS=1 "$lmp" -nocite -log none -var data cloud.data -var steps "$lsteps" -var here "$here" \
      -in "$here/lammps_cloud.in" > lmp.txt 2>&1) &
  lmp_pid=$!
fi
# stage 1 alone (ends before the layer event), with a checkpoint every 1/20 of it (the last at
# its end, for stage 2): the CPU time of the process at each gives where the time goes
cd "$work/s1"
/usr/bin/time -f "%e s wall %U s user" "$slsdem" run "$pipe" --quiet --threads 1 \
  --set run.end_time=$t1 --set modules.dynamics.dem.dt_fraction="$frac" \
  --set outputs.checkpoint.file=ck.h5 --set outputs.checkpoint.every="$(awk -v t="$t1" 'BEGIN { print t / 20 }')" \
  --metrics-tsv m.tsv > out.txt 2> time.txt &
time_pid=$!
cd - > /dev/null
for i in 1 2 3 4 5; do
  s1_pid=$(pgrep -P "$time_pid" | head -1)
  [ -n "$s1_pid" ] && break
  sleep 1
done
: > "$work/s1/timeline.txt"
last=""
while kill -0 "$time_pid" 2> /dev/null; do
  stamp=$(stat -c %Y "$work/s1/ck.h5" 2> /dev/null || true)
  if [ -n "$stamp" ] && [ "$stamp" != "$last" ]; then
    cpu_now=$(ps -o times= -p "$s1_pid" 2> /dev/null || true)
    # which twentieth of the stage the checkpoint is (the file is replaced whole, by rename)
    k=$(HDF5_USE_FILE_LOCKING=FALSE /usr/bin/python3 -c 'import sys, h5py
print(round(h5py.File(sys.argv[1], "r").attrs["time"] / float(sys.argv[2]) * 20))' \
      "$work/s1/ck.h5" "$t1" 2> /dev/null || true)
    [ -n "$cpu_now" ] && [ -n "$k" ] && echo "$k $cpu_now" >> "$work/s1/timeline.txt"
    last=$stamp
  fi
  sleep 1
done
wait "$time_pid"
if [ -n "${E2E_KEEP:-}" ]; then mkdir -p "$E2E_KEEP" && cp "$work/s1/ck.h5" "$E2E_KEEP/ck1.h5"; fi
stage1_metrics
s1_settle=$(metric "$work/s1/m.tsv" dynamics.dem.settle_time)
s1_cpu=$(cpu "$work/s1/time.txt")
echo "20 $s1_cpu" >> "$work/s1/timeline.txt" # the last checkpoint is the end
s1_quiet=$(/usr/bin/python3 -c '
import sys, h5py, numpy as np
s = h5py.File(sys.argv[1], "r")["series"]
t = s["dynamics.dem.kinetic_energy_per_particle/time"][()]
k = s["dynamics.dem.kinetic_energy_per_particle/value"][()]
f = s["dynamics.dem.force_ratio/value"][()]
p = int(np.argmax(k))
for name, ok in (("kinetic energy per grain below 1e-15 J", k < 1e-15), ("and force ratio below 0.2", (k < 1e-15) & (f < 0.2))):
    i = np.nonzero(ok[p:])[0]
    print("%s after its peak at %s" % (name, "%.4g s" % t[p + i[0]] if len(i) else "none"), end="; ")
' "$work/s1/bed_pa12.h5")
echo "slsdem, dt_fraction $frac, one thread:"
awk -v s="$s1_steps" -v p="$s1_ps" -v cs="$s1_cs" -v c="$s1_cpu" -v t="$t1" -v st="${s1_settle:-none}" 'BEGIN {
  printf "  stage 1 (pour, 0-%g ms): %d sub-steps (mean dt %.3g s), %.4g particle-steps (%.1f %% in free flight), %.1f CPU-s, %.3g particle-steps/CPU-s; bed.settled at %s s\n", 1e3 * t, s, t / s, p, 100 * cs / p, c, p / c, st }'
echo "  $s1_quiet"
if [ "$have_lmp" = 1 ]; then
  wait "$lmp_pid"
  loop=$(awk '/^Loop time of/ { print $4 }' "$work/lmp/lmp.txt")
  use=$(awk '/% CPU use with/ { sub("%", "", $1); print $1 }' "$work/lmp/lmp.txt")
  [ -n "$loop" ] || { tail -5 "$work/lmp/lmp.txt"; exit 1; }
  # the first thermo line (time, elapsed s, KE per grain, force ratio) after the peak of the
  # kinetic energy that meets each test (a cloud at rest has no kinetic energy either)
  after_peak='$1 ~ /^[0-9]+$/ && NF == 5 { n++; t[n] = $2; c[n] = $3; k[n] = $4; f[n] = $5; if ($4 > kmax) { kmax = $4; p = n } }'
  quiet=$(awk "$after_peak"' END { for (i = p; i <= n; i++) if (k[i] < 1e-15) { print t[i], c[i]; exit } }' "$work/lmp/lmp.txt")
  settled=$(awk "$after_peak"' END { for (i = p; i <= n; i++) if (k[i] < 1e-15 && f[i] < 0.2) { print t[i], c[i]; exit } }' "$work/lmp/lmp.txt")
  awk -v l="$loop" -v u="$use" -v ls="$lsteps" -v s="$s1_steps" -v p="$s1_ps" -v c="$s1_cpu" -v q="${quiet:-none}" -v st="${settled:-none}" 'BEGIN {
    lc = l * u / 100; lps = 16000 * ls
    printf "LAMMPS, dt 4e-8 s, one thread: stage 1: %d steps, %.4g particle-steps, %.1f CPU-s (loop %.1f s at %.1f %% CPU), %.3g particle-steps/CPU-s\n", ls, lps, lc, l, u, lps / lc
    printf "  kinetic energy per grain first below 1e-15 J after its peak at (t s, elapsed s): %s; with the force ratio below 0.2 too: %s\n", q, st
    printf "factors, stage 1: throughput %.2f x (particle-steps/CPU-s), steps %.2f x fewer, particle-steps %.2f x fewer, end to end %.2f x less CPU time\n", (p / c) / (lps / lc), ls / s, lps / p, lc / c }'
  # CPU seconds at every 1/20 of stage 1: ours at its checkpoints, LAMMPS's elapsed time (the
  # thermo's cpu column) times its CPU share
  echo "  CPU-s by the time (ms) of stage 1: slsdem / LAMMPS"
  awk -v t="$t1" -v u="$use" -v n="$lsteps" 'FNR == 1 { f++ }
    f == 1 { ours[$1] = $2 }
    f == 2 && $1 ~ /^[0-9]+$/ && NF == 5 { lt[$1] = $3 }
    END { for (k = 2; k <= 20; k += 2) { st = int(n * k / 20 / 2500 + 0.5) * 2500
      printf "    %5.2f ms: %7s / %7.1f\n", 1e3 * t * k / 20, (k in ours) ? ours[k] : "-", lt[st] * u / 100 } }' \
    "$work/s1/timeline.txt" "$work/lmp/lmp.txt"
else
  echo "LAMMPS ($lmp) not installed: no comparison"
fi
fi # stage 1
[ -n "$ck_given" ] && stage1_metrics
# stage 2 in LAMMPS, on the other core: slsdem's grains at t_lmp2, converted
l2=0
if [ "$have_lmp" = 1 ] && awk -v a="$t1" -v b="$t_lmp2" -v e="$t_end" 'BEGIN { exit !(a < b && b < e) }'; then
  l2=1
  mkdir -p "$work/lmp2"
  (cd "$work/lmp2" && "$slsdem" run "$pipe" --quiet --threads 1 --restart "$ck1" \
    --set run.end_time="$t_lmp2" --set modules.dynamics.dem.dt_fraction="$frac" \
    --set outputs.checkpoint.file=ck.h5 --set outputs.checkpoint.every=1.0e-5 > out.txt)
  l2_t=$(ck_time "$work/lmp2/ck.h5")
  l2_steps=$(awk -v a="$l2_t" -v e="$t_end" 'BEGIN { printf "%d", (e - a) / 4.0e-8 + 0.5 }')
  (cd "$work/lmp2" && /usr/bin/python3 "$here/checkpoint_to_lammps.py" ck.h5 layer.data 0 2e-3 0 2e-3 0 2e-3 1030 > /dev/null &&
    OMP_NUM_THREADS=1 "$lmp" -nocite -log none -var data layer.data -var steps "$l2_steps" -var here "$here" \
      -in "$here/lammps_cloud.in" > lmp.txt 2>&1) &
  lmp2_pid=$!
fi
# stage 2: the layer, restarted from stage 1's checkpoint (the metrics carry on)
(cd "$work/s2" && /usr/bin/time -f "%e s wall %U s user" "$slsdem" run "$pipe" --quiet --threads 1 \
  --restart "$ck1" --set run.end_time="$t_end" --set modules.dynamics.dem.dt_fraction="$frac" --metrics-tsv m.tsv \
  > out.txt 2> time.txt)
if [ -n "${E2E_KEEP:-}" ]; then mkdir -p "$E2E_KEEP" && cp "$work/s2/bed_pa12.h5" "$work/s2/m.tsv" "$E2E_KEEP/"; fi
all_steps=$(metric "$work/s2/m.tsv" dynamics.dem.steps)
all_ps=$(metric "$work/s2/m.tsv" dynamics.dem.particle_steps)
all_cs=$(metric "$work/s2/m.tsv" dynamics.dem.coasting_steps)
s2_cpu=$(cpu "$work/s2/time.txt")
n_end=$(metric "$work/s2/m.tsv" dynamics.dem.particles)
frozen_end=$(metric "$work/s2/m.tsv" dynamics.dem.frozen)
settle2=$(metric "$work/s2/m.tsv" dynamics.dem.settle_time)
awk -v s="$all_steps" -v s1="$s1_steps" -v p="$all_ps" -v p1="$s1_ps" -v cs="$all_cs" -v cs1="$s1_cs" -v c="$s2_cpu" -v n="$n_end" -v f="$frozen_end" -v st="${settle2:-none}" -v t="$t1" -v te="$t_end" 'BEGIN {
  ss = s - s1; ps = p - p1; css = cs - cs1
  printf "  stage 2 (layer, %g-%g ms): %d sub-steps, %.4g particle-steps of %.4g grain-steps (%.1f %% integrated: frozen deep bed; %d of %d frozen at the end; %.1f %% of the integrated in free flight), %.1f CPU-s; settled %s s after the layer\n", 1e3 * t, 1e3 * te, ss, ps, ss * n, 100 * ps / (ss * n), f, n, 100 * css / ps, c, st }'
# the frozen deep bed over stage 2, from its frames
/usr/bin/python3 -c '
import sys, h5py
fr = h5py.File(sys.argv[1], "r")["frames"]
print("  frozen grains in the frames of stage 2: " + ", ".join("%d at %.3g ms" % (fr[k]["dynamics.dem.frozen"][()].sum(), 1e3 * fr[k].attrs["time"]) for k in sorted(fr.keys())))
' "$work/s2/bed_pa12.h5"
if [ "$l2" = 1 ]; then
  wait "$lmp2_pid"
  loop2=$(awk '/^Loop time of/ { print $4 }' "$work/lmp2/lmp.txt")
  use2=$(awk '/% CPU use with/ { sub("%", "", $1); print $1 }' "$work/lmp2/lmp.txt")
  n2=$(awk '/^Loop time of/ { print $(NF - 1) }' "$work/lmp2/lmp.txt")
  [ -n "$loop2" ] || { tail -5 "$work/lmp2/lmp.txt"; exit 1; }
  awk -v l="$loop2" -v u="$use2" -v ls="$l2_steps" -v n="$n2" -v a="$l2_t" -v e="$t_end" -v t="$t1" \
    -v s="$all_steps" -v s1="$s1_steps" -v p="$all_ps" -v p1="$s1_ps" -v c="$s2_cpu" -v c1="${s1_cpu:-}" -v lc1="${loop:-}" -v lu1="${use:-}" 'BEGIN {
    lc = l * u / 100; lps = n * ls; ss = s - s1; ps = p - p1
    printf "LAMMPS, dt 4e-8 s, one thread: stage 2 (%g-%g ms, from slsdem'"'"'s grains after the layer'"'"'s insertion, no springs): %d steps of %d grains, %.4g particle-steps, %.1f CPU-s (loop %.1f s at %.1f %% CPU), %.3g particle-steps/CPU-s\n", 1e3 * a, 1e3 * e, ls, n, lps, lc, l, u, lps / lc
    printf "factors, stage 2 (slsdem from %g ms): throughput %.2f x (particle-steps integrated/CPU-s), steps %.2f x fewer, particle-steps %.2f x fewer, end to end %.2f x less CPU time\n", 1e3 * t, (ps / c) / (lps / lc), ls / ss, lps / ps, lc / c
    if (c1 != "" && lc1 != "") {
      lcs1 = lc1 * lu1 / 100
      printf "whole layer (0-%g ms), one core: slsdem %.1f CPU-s, LAMMPS %.1f CPU-s: %.2f x less CPU time (goal: 10)\n", 1e3 * e, c1 + c, lcs1 + lc, (lcs1 + lc) / (c1 + c) } }'
fi
