#!/bin/sh
# Every chapter-IV scene of pipelines/ runs, reduced by --set to a fraction of a
# millisecond (fewer photons), and reports the metric its diagnostics promise.
# The physics of the full runs is in docs/scenes.md; this only keeps the scenes
# runnable as the modules change.
# usage: smoke.sh SLSDEM PIPELINES_DIR
slsdem=$1
dir=$2
tmp=${TMPDIR:-/tmp}/scenes_smoke_$$
mkdir -p "$tmp"
trap 'rm -rf "$tmp"' EXIT
fail=0
run() { # scene metric --set...
  scene=$1; metric=$2; shift 2
  if ! "$slsdem" run "$dir/$scene.yaml" --quiet --metrics-tsv "$tmp/m.tsv" \
      --set "outputs.file=$tmp/$scene.h5" "$@" > "$tmp/log" 2>&1; then
    echo "FAIL $scene: exit status"; cat "$tmp/log"; fail=1; return
  fi
  if awk -F'\t' -v k="$metric" '$1 == k { found = 1 } END { exit !found }' "$tmp/m.tsv"; then
    echo "ok   $scene: $metric = $(awk -F'\t' -v k="$metric" '$1 == k { print $2 }' "$tmp/m.tsv")"
  else
    echo "FAIL $scene: no metric $metric"; fail=1
  fi
}
run gusarov_mc_layer radiation.mc_scatter.absorbed_energy --set modules.radiation.mc_scatter.photons=20000
run lin_pc_double_scan diagnostics.arrhenius_density.relative_density --set run.end_time=2.0e-4
run franco_pa12_line diagnostics.energy_density.ED --set run.end_time=3.0e-4 \
  --set modules.radiation.mc_scatter.photons=2000
run multilayer_pa12_probes diagnostics.probes.m2.peak_temperature --set run.end_time=5.0e-4
run multilayer_pa12_layers diagnostics.probes.c2.grain_id --set run.end_time=1.0e-3 \
  --set 'process.layers[0].time=5.0e-4' --set 'process.layers[1].time=2' \
  --set 'process.layers[2].time=3' --set 'process.layers[3].time=4'
run dupin_pa12_sheet sintering.density.relative_density --set run.end_time=2.0e-3
run peek_energy_density sintering.density.relative_density --set run.end_time=3.0e-4
# past 1 ms: the first molten chains coalesce fully and their centres meet (the
# neck conductance once diverged there and the implicit solve failed)
run ni_balling sintering.viscous.internal_steps --set run.end_time=1.5e-3
run letter_d diagnostics.shape.jaccard --set run.end_time=5.0e-4
exit $fail
