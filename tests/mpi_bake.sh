#!/usr/bin/env bash
# The bake sharded over 2 MPI ranks on one machine (mpirun --oversubscribe) writes the V of the
# single-process bake, byte for byte, with the default backend and with cpu-dda.
# Then the same with the default backend on each further map given: an OctoMap, or a world
# (.world/.yaml) mapped first; one that is not there is skipped with a line saying so (a clone
# without ../shared/data).
# Usage: mpi_bake.sh MPIEXEC VANTAGE OFFICE_BT SEMANTICS [MAP_OR_WORLD ...]
set -euo pipefail
mpiexec=$1 vantage=$2 map=$3 semantics=$4
shift 4
# CI runs as root, which OpenMPI refuses unless told (PLATFORM-NOTES.md).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# No network fabric is needed between two ranks on one machine.
export OMPI_MCA_btl=self,vader OMPI_MCA_btl_vader_single_copy_mechanism=none
d=$(mktemp -d)
trap 'rm -rf "$d"' EXIT
for backend in embree cpu-dda; do
  "$vantage" bake "$map" --semantics "$semantics" --backend "$backend" -o "$d/one-$backend" -q > /dev/null
  "$mpiexec" --oversubscribe -np 2 "$vantage" bake "$map" --semantics "$semantics" \
    --backend "$backend" -o "$d/two-$backend" -q --mpi > "$d/two-$backend.out"
  grep -q "sharded over 2 MPI ranks" "$d/two-$backend.out" || { cat "$d/two-$backend.out"; exit 1; }
  for f in visibility_offsets visibility_rows visibility_t_offsets visibility_t_rows \
           strength strength_fused viewpoints targets; do
    cmp "$d/one-$backend/$f.npy" "$d/two-$backend/$f.npy"
  done
  echo "$backend: 2 ranks wrote the single process's V, Vt and strengths"
done
for extra in "$@"; do
  if [[ ! -f "$extra" ]]; then echo "skipped: $extra is not here"; continue; fi
  name=$(basename "${extra%.*}")
  bt="$extra"
  if [[ "$extra" == *.world || "$extra" == *.yaml ]]; then
    bt="$d/$name.bt"
    "$vantage" map "$extra" -o "$bt" -q > /dev/null
  fi
  "$vantage" bake "$bt" --semantics "$semantics" -o "$d/one-$name" -q > /dev/null
  "$mpiexec" --oversubscribe -np 2 "$vantage" bake "$bt" --semantics "$semantics" \
    -o "$d/two-$name" -q --mpi > "$d/two-$name.out"
  for f in visibility_offsets visibility_rows visibility_t_offsets visibility_t_rows \
           strength strength_fused; do
    cmp "$d/one-$name/$f.npy" "$d/two-$name/$f.npy"
  done
  echo "$name: 2 ranks wrote the single process's V, Vt and strengths"
done
# A bad input ends every rank with one error line from rank 0 and a non-zero exit.
if "$mpiexec" --oversubscribe -np 2 "$vantage" bake "$d/missing.bt" --semantics "$semantics" \
     -o "$d/never" -q --mpi > "$d/bad.out" 2> "$d/bad.err"; then
  echo "a missing map was baked"; exit 1
fi
grep -q "^vantage: error: .*missing.bt" "$d/bad.err" || { cat "$d/bad.err"; exit 1; }
[[ ! -e "$d/never" ]] || { echo "a failed bake left its output"; exit 1; }
echo "a missing map: one error line, no output"
