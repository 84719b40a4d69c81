#!/bin/sh
# Trend checks of chapter IV on reduced scenes, through `slsdem run`.
#
# Each condition is run with the beam (or hatch) shifted across the lattice by
# 0, 1/4 and 1/2 grain radius: on a regular bed the measured width, depth and
# density move in whole grains as the beam moves relative to the grain columns,
# and that spread is the noise of the measurement (the runs are otherwise
# deterministic; the Monte Carlo runs also change seed with each shift). A trend
# "B > A" passes when min(B) - max(A) exceeds the larger of the two spreads and
# is > 0, i.e. the effect is larger than the noise measured here, at no tuned
# threshold. A gap equal to the spread (both whole grains) fails: the comparison
# allows 1e-9 of the value for the rounding of the averaged widths.
#
# usage: trend.sh SLSDEM CASE      CASE: line | scatter | density_power | density_preheat
#        (SCATTER_POWER=W: the scatter case at W instead of 4 W)
set -e
slsdem=$1
case_=$2
here=$(dirname "$0")
tmp=${TMPDIR:-/tmp}/scenes_trend_$$
mkdir -p "$tmp"
trap 'rm -rf "$tmp"' EXIT
fail=0

# metric FILE NAME
metric() { awk -F'\t' -v k="$2" '$1 == k { print $2 }' "$1"; }

# runs YAML METRIC LABEL OFFSET_KEY_TEMPLATE... collects "value" lines in $tmp/LABEL
# $1 yaml, $2 label, $3 kind (line|sheet), remaining: --set arguments
collect() {
  yaml=$1; label=$2; kind=$3; shift 3
  : > "$tmp/$label.width"; : > "$tmp/$label.depth"; : > "$tmp/$label.density"
  : > "$tmp/$label.absorbed"
  k=0
  for off in 0 6.25e-6 1.25e-5; do
    k=$((k + 1))
    if [ "$kind" = line ]; then
      y=$(awk -v o="$off" 'BEGIN { printf "%.9g", 4.0e-4 + o }')
      "$slsdem" run "$here/$yaml" --quiet --metrics-tsv "$tmp/run.tsv" --set run.seed=$k \
        --set "process.laser.path[0].from=[0, $y]" --set "process.laser.path[0].to=[1.2e-3, $y]" \
        --set "modules.diagnostics.melt_track.start=0 $y" \
        --set "modules.diagnostics.melt_track.end=1.2e-3 $y" "$@" > /dev/null
    else
      "$slsdem" run "$here/$yaml" --quiet --metrics-tsv "$tmp/run.tsv" --set run.seed=$k \
        --set "process.laser.hatch.rectangle.min=[0, $off]" \
        --set "process.laser.hatch.rectangle.max=[6.0e-4, $(awk -v o="$off" 'BEGIN { printf "%.9g", 4.5e-4 + o }')]" \
        "$@" > /dev/null
    fi
    metric "$tmp/run.tsv" diagnostics.melt_track.width >> "$tmp/$label.width"
    metric "$tmp/run.tsv" diagnostics.melt_track.depth >> "$tmp/$label.depth"
    metric "$tmp/run.tsv" sintering.density.relative_density >> "$tmp/$label.density"
    awk -F'\t' '$1 ~ /^radiation\..*\.absorbed_energy$/ { a = $2 } $1 ~ /^radiation\..*\.launched_energy$/ { l = $2 }
      END { if (l > 0) printf "%.3f\n", a / l }' "$tmp/run.tsv" >> "$tmp/$label.absorbed"
  done
}

# greater QUANTITY A B: B exceeds A by more than the spreads
greater() {
  q=$1; a=$2; b=$3
  line=$(awk 'NR == FNR { if (NF) { a[++na] = $1 } next } NF { b[++nb] = $1 }
    END {
      amin = a[1]; amax = a[1]; for (i = 2; i <= na; i++) { if (a[i] < amin) amin = a[i]; if (a[i] > amax) amax = a[i] }
      bmin = b[1]; bmax = b[1]; for (i = 2; i <= nb; i++) { if (b[i] < bmin) bmin = b[i]; if (b[i] > bmax) bmax = b[i] }
      sa = amax - amin; sb = bmax - bmin; s = sa > sb ? sa : sb; gap = bmin - amax
      ok = (na > 0 && nb > 0 && gap > 0 && gap > s + 1e-9 * (amax > 0 ? amax : -amax))
      printf "%s %.6g..%.6g -> %.6g..%.6g gap %.3g noise %.3g\n", ok ? "ok  " : "FAIL", amin, amax, bmin, bmax, gap, s
    }' "$tmp/$a.$q" "$tmp/$b.$q")
  echo "$q $a < $b: $line"
  case $line in FAIL*) fail=1 ;; esac
}

# not_greater QUANTITY A B: max(B) <= max(A) + spread (B is not larger than A)
not_greater() {
  q=$1; a=$2; b=$3
  line=$(awk 'NR == FNR { if (NF) { a[++na] = $1 } next } NF { b[++nb] = $1 }
    END {
      amin = a[1]; amax = a[1]; for (i = 2; i <= na; i++) { if (a[i] < amin) amin = a[i]; if (a[i] > amax) amax = a[i] }
      bmin = b[1]; bmax = b[1]; for (i = 2; i <= nb; i++) { if (b[i] < bmin) bmin = b[i]; if (b[i] > bmax) bmax = b[i] }
      sa = amax - amin; sb = bmax - bmin; s = sa > sb ? sa : sb
      ok = (na > 0 && nb > 0 && bmax <= amax + s + 1e-12)
      printf "%s %.6g..%.6g vs %.6g..%.6g noise %.3g\n", ok ? "ok  " : "FAIL", amin, amax, bmin, bmax, s
    }' "$tmp/$a.$q" "$tmp/$b.$q")
  echo "$q $b not above $a: $line"
  case $line in FAIL*) fail=1 ;; esac
}

# greater_paired QUANTITY A B NOISE_LABEL: at every beam offset B exceeds A by more
# than the seed noise, measured as the spread of NOISE_LABEL (B's first offset
# and its rerun with another seed).
greater_paired() {
  q=$1; a=$2; b=$3; n=$4
  line=$(awk 'FILENAME == ARGV[1] { if (NF) a[++na] = $1; next }
    FILENAME == ARGV[2] { if (NF) b[++nb] = $1; next }
    NF { c[++nc] = $1 }
    END {
      cmin = c[1]; cmax = c[1]; for (i = 2; i <= nc; i++) { if (c[i] < cmin) cmin = c[i]; if (c[i] > cmax) cmax = c[i] }
      noise = cmax - cmin; dmin = 1e300; ok = (na > 0 && na == nb && nc > 1)
      for (i = 1; i <= na; i++) { d = b[i] - a[i]; if (d < dmin) dmin = d; if (!(d > 0 && d > noise + 1e-9 * (b[i] > 0 ? b[i] : -b[i]))) ok = 0 }
      printf "%s smallest paired difference %.3g, seed noise %.3g\n", ok ? "ok  " : "FAIL", dmin, noise
    }' "$tmp/$a.$q" "$tmp/$b.$q" "$tmp/$n.$q")
  echo "$q $a < $b at each offset: $line"
  case $line in FAIL*) fail=1 ;; esac
}

BL='modules.radiation.beer_lambert={grid_spacing: 5.0e-5}'
MCG='modules.radiation.mc_scatter={photons: 20000, albedo: 0.5, anisotropy: 0.9, extinction: 33000, grid_spacing: 5.0e-5}'
P4="process.laser.path[0].power=${SCATTER_POWER:-4.0}"
VE='modules.sintering.viscoelastic={}'
BD='modules.sintering.bubble_dissolution={}'

case $case_ in
line)
  # IV-1.4.2 / Fig. IV-1.10: width and depth grow with ED = P/(v phi); ED x 4.
  collect line.yaml low line --set "$BL" --set process.laser.path[0].speed=1.0
  collect line.yaml mid line --set "$BL" --set process.laser.path[0].speed=0.5
  collect line.yaml high line --set "$BL" --set process.laser.path[0].speed=0.25
  greater width low high
  greater depth low high
  greater width low mid
  greater depth mid high
  ;;
scatter)
  # IV-1.4.3 / Fig. IV-1.11: the thesis finds the line wider and shallower with
  # scattering than with Defauchy's volumetric source (Beer-Lambert, alpha = 9000
  # 1/m, IV-1.4.2), because scattering puts the energy closer to the surface
  # (IV-1.1, Fig. IV-1.1, IV-1.12). The thesis does not print the optics of its
  # PA12 Monte Carlo runs; here: anisotropy g = 0.9 (Table IV-1.1, the thesis's
  # value for a CO2 laser), the total extinction of the bed from Gusarov's
  # dependent-scattering estimate alpha = 3(1 - eps)/(2 eps D) = 3.3e4 1/m for
  # 50 um grains at fraction pi/6 (physics notes, variant B), and albedo 0.5,
  # which absorbs the same fraction of the launched power as the Beer-Lambert
  # run (0.870 against 0.869), so that the runs differ in where the energy goes,
  # not in how much. P = 4 W (ED 1.6e4 J/m^2): at 3 W the width moves by less
  # than one grain at some offsets (docs/scenes.md has the sweep over power;
  # SCATTER_POWER=W runs this case at another power, for that table only).
  # Asserted: wider and shallower, by more than the offset spread, and at each
  # offset by more than the seed noise of the Monte Carlo run.
  collect line.yaml bl line --set "$BL" --set "$P4"
  collect line.yaml mc line --set "$MCG" --set "$P4"
  head -n 1 "$tmp/mc.width" > "$tmp/seeds.width"
  head -n 1 "$tmp/mc.depth" > "$tmp/seeds.depth"
  "$slsdem" run "$here/line.yaml" --quiet --metrics-tsv "$tmp/run.tsv" --set run.seed=11 \
    --set "$MCG" --set "$P4" > /dev/null
  metric "$tmp/run.tsv" diagnostics.melt_track.width >> "$tmp/seeds.width"
  metric "$tmp/run.tsv" diagnostics.melt_track.depth >> "$tmp/seeds.depth"
  greater width bl mc
  greater depth mc bl
  greater_paired width bl mc seeds
  greater_paired depth mc bl seeds
  echo "absorbed / launched: Beer-Lambert $(tr '\n' ' ' < "$tmp/bl.absorbed")- Monte Carlo $(tr '\n' ' ' < "$tmp/mc.absorbed")"
  ;;
density_power)
  # IV-2.2 / Fig. IV-2.9: density grows with E_rho (8 W -> 20 W, 1.36 -> 3.40 J/cm^2).
  collect sheet.yaml low sheet --set "$VE" --set "$BD" --set process.laser.hatch.power=8
  collect sheet.yaml high sheet --set "$VE" --set "$BD" --set process.laser.hatch.power=20
  greater density low high
  ;;
density_preheat)
  # IV-3.2 / Fig. IV-3.2: density grows with the preheating temperature (20 C -> 170 C).
  collect sheet.yaml cold sheet --set "$VE" --set "$BD" --set scene.initial_temperature=293.15
  collect sheet.yaml hot sheet --set "$VE" --set "$BD" --set scene.initial_temperature=443.15
  greater density cold hot
  ;;
*) echo "unknown case $case_"; exit 2 ;;
esac
exit $fail
