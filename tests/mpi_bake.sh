#!/usr/bin/env bash
# The bake sharded over 2 MPI ranks on one machine (mpirun --oversubscribe) writes the V of the
# single-process bake, byte for byte, with the default backend and with cpu-dda.
# Usage: mpi_bake.sh MPIEXEC VANTAGE OFFICE_BT SEMANTICS
set -euo pipefail
mpiexec=$1 vantage=$2 map=$3 semantics=$4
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
# A bad input ends every rank with one error line from rank 0 and a non-zero exit.
if "$mpiexec" --oversubscribe -np 2 "$vantage" bake "$d/missing.bt" --semantics "$semantics" \
     -o "$d/never" -q --mpi > "$d/bad.out" 2> "$d/bad.err"; then
  echo "a missing map was baked"; exit 1
fi
grep -q "^vantage: error: .*missing.bt" "$d/bad.err" || { cat "$d/bad.err"; exit 1; }
[[ ! -e "$d/never" ]] || { echo "a failed bake left its output"; exit 1; }
echo "a missing map: one error line, no output"
