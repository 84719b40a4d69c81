#!/bin/sh
# multirate_restart.sh SLSDEM MODULE_DIR PIPELINE: a run with multi-rate steps that writes a
# checkpoint on its way, and the run restarted from that checkpoint, end with the same bits
# (the rows' rate classes and mean motion are kept in the checkpoint); the run settles, and
# some rows took the fine sub-steps.
set -eu
slsdem=$1 moddir=$2 pipe=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
set -- --quiet --threads 1 --module-path "$moddir" --set modules.dynamics.dem.multirate=2 \
  --set "outputs.frames.fields=[position, velocity]"
"$slsdem" run "$pipe" "$@" --set "outputs.file=$dir/whole.h5" \
  --set "outputs.checkpoint.file=$dir/ck.h5" --set outputs.checkpoint.every=3.0e-4 \
  --metrics-tsv "$dir/m.tsv"
"$slsdem" run "$pipe" "$@" --restart "$dir/ck.h5" --set "outputs.file=$dir/rest.h5"
for c in position_x position_y position_z velocity_x velocity_y velocity_z; do
  # the whole run's last frame against the restart's only one
  h5diff -q "$dir/whole.h5" "$dir/rest.h5" "/frames/000001/$c" "/frames/000000/$c" ||
    { echo "the restart differs in $c"; exit 1; }
done
awk -F '\t' '$1 == "dynamics.dem.fine_steps" { f = $2 } $1 == "dynamics.dem.settled_count" { s = $2 }
  END { print "fine row-steps " f ", settled " s; exit !(f > 0 && s >= 1) }' "$dir/m.tsv"
