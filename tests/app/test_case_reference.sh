#!/usr/bin/env bash
# docs/case-reference.md is the text `cubefsi --case-reference` generates from
# the case reader's schema and the meanings table (io/CaseReference.cpp):
#   - the command exits 0, which it does only when every key has a meaning
#     and every meaning names a key (otherwise exit 1 naming them);
#   - the file in docs/ equals its output, so it cannot go stale;
#   - a few keys of each kind appear with their type, default and range.
#   test_case_reference.sh path/to/cubefsi
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../support/test_lib.sh" "$1"
doc="$root/docs/case-reference.md"

# shellcheck disable=SC2046
mpirun $(cubefsi_mpirun_flags 1) "$exe" --case-reference >"$work/generated.md" 2>"$work/stderr"
rc=$?
if [ "$rc" -ne 0 ]; then
  fail "cubefsi --case-reference exited $rc"; cat "$work/stderr"
fi
if ! diff -u "$doc" "$work/generated.md" >"$work/diff"; then
  fail "docs/case-reference.md differs from 'cubefsi --case-reference'; regenerate it:"
  echo "  build/app/cubefsi --case-reference > docs/case-reference.md"
  head -40 "$work/diff"
fi

# Spot checks of the generated text: required key, range, names, list placeholder, variant.
has() { grep -qF -- "$1" "$work/generated.md" || fail "generated reference lacks: $1"; }
has '| `fluid.viscosity` | number | required | >= 0 |'
has '| `time.cfl` | number | none | in (0, 1] |'
has '| `poisson.solver` | name | `multigrid` | rbsor, multigrid, mgcg |'
has '| `mesh.cells_per_cube` | integer | `16` | 4, 8, 16, 32, 64 |'
has '| `solids[].shape.radius` | number | required | > 0 |'
has 'Only when type is circle, sphere.'
has '| `boundary.<face>.type` | name | required | wall, slip, periodic, inflow, outflow |'
has '| `solids[].name` | string | `solid<index>` |'
n=$(grep -c '^| `' "$work/generated.md")
[ "$n" -ge 70 ] || fail "only $n keys in the reference"

# Every other rank count prints it once (rank 0).
# shellcheck disable=SC2046
out=$(mpirun $(cubefsi_mpirun_flags 2) "$exe" --case-reference 2>&1)
n=$(grep -c '^# Case file reference' <<<"$out")
[ "$n" -eq 1 ] || fail "at 2 ranks the reference was printed $n times"

finish "case_reference: all checks passed"
