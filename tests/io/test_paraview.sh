#!/usr/bin/env bash
# ParaView opens cubefsi's output as a user would: a short 2D run (the heavy
# disc, 2 ranks) and a short 3D run (the soft sphere, 3 ranks), each read by
# pvpython with the legacy XDMF reader and both Xdmf3 readers and checked by
# paraview_check.py (bounds and plane, particle cells, arrays, values, time
# steps). The rendered PNGs stay in the build tree for a look:
#   build/tests/io/paraview/{fields2d,fields3d}.png
#   test_paraview.sh path/to/cubefsi
set -uo pipefail
exe=$1
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
source "$here/../../scripts/env.sh"
cases="$CUBEFSI_ROOT/cases"
pictures="$PWD/paraview"
mkdir -p "$pictures"
work=$(mktemp -d)
xvfb_pid=""
cleanup() {
  [ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
cd "$work" || exit 1

for tool in pvpython Xvfb; do
  if ! command -v "$tool" >/dev/null; then
    echo "FAIL: $tool not found: apt install paraview python3-paraview xvfb (scripts/test.sh does)"
    exit 1
  fi
done

# Our own X server for each ParaView check, on a display number it picks
# and reports once it accepts connections (xvfb-run -a races with other
# servers starting). One server per check: a server that a check's renderer
# left unusable (seen once on a loaded machine: "bad X server connection"
# for the second check) cannot fail the next one.
start_x() {
  rm -f "$work/display"
  Xvfb -displayfd 3 -screen 0 1024x768x24 -nolisten tcp 3>"$work/display" 2>"$work/xvfb.log" &
  xvfb_pid=$!
  for _ in $(seq 100); do
    [ -s "$work/display" ] && break
    sleep 0.1
  done
  if [ ! -s "$work/display" ]; then
    echo "FAIL: Xvfb did not start"; cat "$work/xvfb.log"; exit 1
  fi
  export DISPLAY=":$(head -n1 "$work/display")"
}
stop_x() {
  kill "$xvfb_pid" 2>/dev/null
  wait "$xvfb_pid" 2>/dev/null
  xvfb_pid=""
}

failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

run() { # run NP NAME case.yaml --set ...
  local np=$1 name=$2
  shift 2
  # shellcheck disable=SC2046
  if ! mpirun $(cubefsi_mpirun_flags "$np") "$exe" "$@" --set output.directory="$work/$name" --quiet \
      >"$work/$name.log" 2>&1; then
    fail "$name: the run failed"; tail -5 "$work/$name.log"
  fi
}
run 2 out2d "$cases/heavy_disc_settling.yaml" --set mesh.cells_per_cube=8 --set time.end=0.2 \
  --set output.every_time=0.1
run 3 out3d "$cases/soft_sphere_cube.yaml" --set mesh.cells_per_cube=8 --set time.end=0.02 \
  --set output.every_steps=1

check() { # check NAME DIM LO HI PNG
  local name=$1
  start_x
  if ! pvpython "$here/paraview_check.py" "$work/$name" "$2" "$3" "$4" "$pictures/$5" >"$work/$name.pv.log" 2>&1; then
    fail "$name: ParaView check"; grep -v '^ *[0-9]* *0x' "$work/$name.pv.log" | tail -20
  else
    tail -1 "$work/$name.pv.log"
  fi
  stop_x
}
check out2d 2 0,0 1,2 fields2d.png
check out3d 3 0,0,0 1,1,1 fields3d.png

if [ "$failures" -ne 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "ParaView reads the 2D and 3D output; pictures in $pictures"
