#!/bin/sh
# The thesis bed's whole layer (pipelines/bed_pa12.yaml: the pour, 0-19.9 ms, then the new
# 300 um layer, 19.9-40 ms) at several Young's moduli of the grains: what a softer contact
# buys and what it changes. The Hertz collision time grows as E^(-2/5), and with it the
# adaptive step. For each modulus E (Pa) and seed, stage 1 on one thread, then stage 2 from
# its checkpoint, then bed_state.py on each stage's final checkpoint. Prints one row per run:
# sub-steps and CPU-s of each stage and of the whole layer, the bulk packing fraction (more
# than 3 diameters from floor and surface) and contacts per grain at 19.9 and at 40 ms, the
# median and largest overlap of the touching pairs over their diameter at 40 ms, the frozen
# grains at 40 ms, and when the layer first meets the settle test of e2e_compare.sh (kinetic
# energy per grain below 1e-15 J and mean min(1, |F|/mg) below 0.2, after its peak).
# The pour is chaotic: the spread between seeds at one modulus is the noise any difference
# between moduli must exceed. The dt_fraction is e2e_compare.sh's 0.05 unless given.
# usage: bed_stiffness_study.sh SLSDEM "E1 E2 ..." [SEEDS [DT_FRACTION]]
#        (needs /usr/bin/python3 with h5py; CPU: a CPU to pin the runs to with taskset;
#        STUDY_KEEP=DIR keeps each stage's checkpoint as DIR/ck{1,2}_E_sSEED.h5; STUDY_T1 and
#        STUDY_END, s, move the end of stage 1 and of the run, for a smoke run)
set -eu
slsdem=${1:?usage: bed_stiffness_study.sh path/to/slsdem "E1 E2 ..." [SEEDS [DT_FRACTION]]}
case $slsdem in # the runs start in a scratch folder
*/*) slsdem=$(cd "$(dirname "$slsdem")" && pwd)/$(basename "$slsdem") ;;
esac
moduli=${2:?Young moduli, Pa}
seeds=${3:-1}
frac=${4:-0.05}
t1=${STUDY_T1:-0.0199}
t_end=${STUDY_END:-0.04}
here=$(cd "$(dirname "$0")" && pwd)
pipe=$here/../../pipelines/bed_pa12.yaml
work=${TMPDIR:-/tmp}/slsdem_stiffness_study_$$
mkdir -p "$work"
trap 'rm -rf "$work"' EXIT
pin=""
[ -n "${CPU:-}" ] && pin="taskset -c $CPU"
metric() { awk -F'\t' -v k="$2" '$1 == k { print $2 }' "$1"; }
state() { # bulk packing, contacts per grain, overlap median and max
  /usr/bin/python3 "$here/bed_state.py" --row "$1" 2e-3 2e-3 | awk '{ print $1, $2, $5, $6 }'
}
settled() { # the first series time after the kinetic energy's peak that meets the test
  /usr/bin/python3 -c '
import sys, h5py, numpy as np
s = h5py.File(sys.argv[1], "r")["series"]
t = s["dynamics.dem.kinetic_energy_per_particle/time"][()]
k = s["dynamics.dem.kinetic_energy_per_particle/value"][()]
f = s["dynamics.dem.force_ratio/value"][()]
p = int(np.argmax(k))
i = np.nonzero((k[p:] < 1e-15) & (f[p:] < 0.2))[0]
print("%.4g" % t[p + i[0]] if len(i) else "none")' "$1"
}
printf "%-9s %-4s %9s %8s %7s %6s %9s %8s %8s %7s %6s %9s %9s %7s %9s\n" E seed steps_1 CPU-s_1 \
  phi_1 cont_1 steps_all CPU-s_2 CPU-s_all phi_2 cont_2 overlap_md overlap_mx frozen settled_s
for e in $moduli; do
  for seed in $seeds; do
    d=$work/E${e}_s$seed
    mkdir -p "$d/s1" "$d/s2"
    common="--quiet --threads 1 --set run.seed=$seed --set scene.materials.pa12.youngs_modulus=$e"
    common="$common --set modules.dynamics.dem.dt_fraction=$frac --set outputs.checkpoint.file=ck.h5"
    # shellcheck disable=SC2086 # the options are words
    (cd "$d/s1" && /usr/bin/time -f "%U" -o time.txt $pin "$slsdem" run "$pipe" $common \
      --set run.end_time="$t1" --set outputs.checkpoint.every="$t1" --metrics-tsv m.tsv > out.txt)
    # shellcheck disable=SC2086
    (cd "$d/s2" && /usr/bin/time -f "%U" -o time.txt $pin "$slsdem" run "$pipe" $common \
      --restart ../s1/ck.h5 --set run.end_time="$t_end" --set outputs.checkpoint.every="$t_end" \
      --metrics-tsv m.tsv > out.txt)
    s1=$(state "$d/s1/ck.h5")
    s2=$(state "$d/s2/ck.h5")
    awk -v e="$e" -v s="$seed" -v n1="$(metric "$d/s1/m.tsv" dynamics.dem.steps)" \
      -v c1="$(cat "$d/s1/time.txt")" -v st1="$s1" -v n="$(metric "$d/s2/m.tsv" dynamics.dem.steps)" \
      -v c2="$(cat "$d/s2/time.txt")" -v st2="$s2" -v fz="$(metric "$d/s2/m.tsv" dynamics.dem.frozen)" \
      -v se="$(settled "$d/s2/bed_pa12.h5")" 'BEGIN {
      split(st1, a, " "); split(st2, b, " ")
      printf "%-9s %-4s %9d %8.1f %7s %6s %9d %8.1f %9.1f %7s %6s %9s %9s %7d %9s\n",
        e, s, n1, c1, a[1], a[2], n, c2, c1 + c2, b[1], b[2], b[3], b[4], fz, se }'
    if [ -n "${STUDY_KEEP:-}" ]; then
      mkdir -p "$STUDY_KEEP"
      cp "$d/s1/ck.h5" "$STUDY_KEEP/ck1_${e}_s$seed.h5"
      cp "$d/s2/ck.h5" "$STUDY_KEEP/ck2_${e}_s$seed.h5"
    fi
  done
done
