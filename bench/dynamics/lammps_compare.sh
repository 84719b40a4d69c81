#!/bin/sh
# Throughput of the same resting PA12 bed (16000 and 64000 spheres of 50 um)
# in LAMMPS GRANULAR (pair gran/hertz/history, one process, one thread) and in
# the dynamics.dem kernel (bench_dynamics throughput, one thread), run
# alternately so both see the same machine load; prints particle-steps per
# CPU-second (LAMMPS: its loop time times its reported CPU use) and per
# wall-second, and the ratios. Usage: lammps_compare.sh BENCH_DYNAMICS [steps] [lmp]
bench=${1:?usage: lammps_compare.sh path/to/bench_dynamics [steps] [lmp]}
steps=${2:-500}
lmp=${3:-lmp}
here=$(dirname "$0")
dt=5.2626e-09 # the step bench_dynamics throughput prints: 0.01 t_c(1 m/s)
ours=$("$bench" throughput "$steps" 1)
printf '%s\n' "$ours"
for shape in "20 40" "40 40"; do
  set -- $shape
  n=$(($1 * $1 * $2))
  walls=""
  cpus=""
  for rep in 1 2 3; do
    out=$(OMP_NUM_THREADS=1 "$lmp" -nocite -log none -var nx "$1" -var nz "$2" -var steps "$steps" \
          -var dt "$dt" -in "$here/lammps_settle.in" 2>&1)
    # the timed run is the second (the first warms up); LAMMPS's lattice has a layer more
    # than nx x nx x nz: its own atom count
    loop=$(printf '%s\n' "$out" | awk '/^Loop time of/ {l = $4} END {print l}')
    use=$(printf '%s\n' "$out" | awk '/% CPU use with/ {sub("%", "", $1); u = $1} END {print u}')
    atoms=$(printf '%s\n' "$out" | awk '/^Loop time of/ {a = $(NF - 1)} END {print a}')
    [ -z "$loop" ] && { printf '%s\n' "$out" | tail -5; exit 1; }
    walls="$walls $loop"
    cpus="$cpus $(awk -v l="$loop" -v u="${use:-100}" 'BEGIN { printf "%.6g", l * u / 100 }')"
  done
  lmp_wall=$(printf '%s\n' $walls | sort -g | awk -v n="$atoms" -v s="$steps" 'NR == 2 { printf "%.6e", n * s / $1 }')
  lmp_cpu=$(printf '%s\n' $cpus | sort -g | awk -v n="$atoms" -v s="$steps" 'NR == 2 { printf "%.6e", n * s / $1 }')
  our_wall=$(printf '%s\n' "$ours" | awk -v n="$n" '$1 == n && $2 == 1 { print $4 }')
  our_cpu=$(printf '%s\n' "$ours" | awk -v n="$n" '$1 == n && $2 == 1 { print $6 }')
  awk -v n="$n" -v lw="$lmp_wall" -v lc="$lmp_cpu" -v ow="$our_wall" -v oc="$our_cpu" 'BEGIN {
    printf "%6d particles: per CPU-s LAMMPS gran/hertz/history %.3e, dynamics.dem %.3e, ratio %.2f | per wall-s %.3e, %.3e, ratio %.2f (medians of 3 / 5)\n", n, lc, oc, oc / lc, lw, ow, ow / lw }'
done
