#!/bin/sh
# Restitution of dynamics.dem measured by diagnostics.rebound on rebound.yaml
# (two grains released from a 0.3 um overlap, a wall rebound, a grain-grain
# rebound, a second wall rebound), against closed forms.
#
# usage: check_rebound.sh SLSDEM elastic|study
#
# elastic: restitution 1 (no damping). The release speed of each grain is the
#   Hertz energy of the overlap, 1/2 m* v_rel^2 = 2/5 k d0^(5/2), k = 4/3 E* sqrt(R*),
#   v = v_rel / 2; every later flight has the same speed. Tolerance 1e-3: the
#   error budget of velocity Verlet at the default step t_c/100 (phase error
#   (w dt)^2/24 ~ 4e-5 per contact, validation_dynamics_collision).
# study: restitution 0.5, `slsdem study` of dt_fraction from 0.04 to 0.0025.
#   The error of e has a part ~(dt/t_c)^1.25 whose sign depends on where in a
#   step the contact starts (the damping ~ d^(1/4) switches on inside it), so
#   it need not fall at every halving of the step; the worst of the three
#   collisions (three different onset phases) must fall at every quartering
#   (the bound falls 4^1.25 = 5.7 times), and at the default step 0.01 be
#   within the 2e-3 that validation_dynamics_collision derives for it.
set -e
slsdem=$1
mode=$2
here=$(dirname "$0")
tmp=${TMPDIR:-/tmp}/dynamics_rebound_$$
mkdir -p "$tmp"
trap 'rm -rf "$tmp"' EXIT

case $mode in
elastic)
  "$slsdem" run "$here/rebound.yaml" --quiet --metrics-tsv "$tmp/run.tsv" \
    --set scene.materials.pa12.restitution=1.0 > /dev/null
  # rebound.yaml: r = 25 um, overlap 0.3 um, pipelines/materials/pa12.yaml
  awk -F'\t' 'BEGIN { E = 800e6; nu = 0.38; r = 25e-6; rho = 1030; d0 = 0.3e-6; pi = atan2(0, -1)
      k = 4.0 / 3.0 * E / (2 * (1 - nu * nu)) * sqrt(r / 2); ms = 4.0 / 3.0 * pi * r^3 * rho / 2
      v = sqrt(4 * k * d0^2.5 / (5 * ms)) / 2 }
    { m[$1] = $2 }
    END {
      ok = 1
      f = m["diagnostics.rebound.flights"] + 0
      printf "flights %d (4 or more expected)\n", f; if (f < 4) ok = 0
      s = m["diagnostics.rebound.speed_1"] + 0; d = s / v - 1
      printf "release speed %.9g, Hertz %.9g, relative error %.2e\n", s, v, d
      if (!(d < 1e-3 && d > -1e-3)) ok = 0
      for (i = 1; i <= 3; i++) {
        e = m["diagnostics.rebound.restitution_" i]; d = e - 1
        printf "restitution_%d %.9g, error %.2e\n", i, e, d
        if (e == "" || !(d < 1e-3 && d > -1e-3)) ok = 0
      }
      if (!ok) { print "FAIL"; exit 1 }
      print "ok"
    }' "$tmp/run.tsv"
  ;;
study)
  "$slsdem" study "$here/rebound.yaml" --jobs 1 \
    --vary modules.dynamics.dem.dt_fraction=0.04,0.02,0.01,0.005,0.0025 \
    --metric diagnostics.rebound.restitution --reference 0.5 --table "$tmp/study.csv"
  awk -F',' 'NR == 1 { for (c = 1; c <= NF; c++) col[$c] = c; next }
    {
      n++; f[n] = $(col["modules.dynamics.dem.dt_fraction"]) + 0
      fl[n] = $(col["diagnostics.rebound.flights"]) + 0; w[n] = 0
      for (i = 1; i <= 3; i++) {
        d = $(col["diagnostics.rebound.restitution_" i]) - 0.5; if (d < 0) d = -d
        if (d > w[n]) w[n] = d
      }
    }
    END {
      ok = n == 5
      for (i = 1; i <= n; i++) {
        printf "dt_fraction %-7g worst |e - 0.5| of three collisions %.3e (flights %d)\n", f[i], w[i], fl[i]
        if (fl[i] < 4) ok = 0
        if (i > 2 && !(w[i] < w[i - 2])) { printf "  not below the row with 4 x the step\n"; ok = 0 }
        if (f[i] == 0.01 && !(w[i] <= 2e-3)) { printf "  above 2e-3 at the default step\n"; ok = 0 }
      }
      if (!ok) { print "FAIL"; exit 1 }
      print "ok"
    }' "$tmp/study.csv"
  ;;
*) echo "unknown mode $mode"; exit 2 ;;
esac
