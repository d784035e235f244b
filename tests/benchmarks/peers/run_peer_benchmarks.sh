#!/usr/bin/env bash
# poincare against its peers, side by side in one run (docs/performance.md):
#   - the coupled hoppers for 100 simulated s: poincare, a hand-written C++ loop with the same
#     integrator and event isolation, SciPy's solve_ivp with events, GNU Octave's ode45 with
#     Events (its own event location, and polished to the same 1e-12 s);
#   - the SemiQuad walker for 10 steps: poincare against a bare MultibodyModel loop;
#   - the coupled hoppers' limit cycle: FindLimitCycle against SciPy's Levenberg-Marquardt
#     (least_squares) around solve_ivp;
#   - rings of 1, 10, 100 and 1000 coupled oscillators: poincare against a hand-written loop,
#     and from 1 to 2000 oscillators for the scaling figure (ring_scaling.svg, gnuplot);
#   - the integrators: the hoppers' 100 s and limit cycle with Dormand-Prince 5(4) and 8(5,3)
#     against SciPy's DOP853, and a stiff DC motor with Radau5 against SciPy's Radau.
# Installs what is missing (Debian packages; root or sudo), builds the one program it needs
# (Release) and prints one table.
#
#   tests/benchmarks/peers/run_peer_benchmarks.sh           # everything (about 5 minutes idle)
#   tests/benchmarks/peers/run_peer_benchmarks.sh --quick   # fewer repeats, no polished Octave
#
# Environment: BUILD_DIR (default build-bench), JOBS (default 2), OUT (results folder,
# default $BUILD_DIR/peers).
set -euo pipefail

quick=0
[ "${1:-}" = "--quick" ] && quick=1

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
cd "$root"
build_dir="${BUILD_DIR:-build-bench}"
jobs="${JOBS:-2}"
out="${OUT:-$build_dir/peers}"

# Debian packages: the build's, SciPy and Octave. Only the missing ones are installed.
need=""
for p in build-essential cmake ninja-build pkg-config libeigen3-dev libsimbody-dev \
         liburdfdom-dev libceres-dev libgtest-dev libgmock-dev libbenchmark-dev \
         python3 python3-numpy python3-scipy octave gnuplot-nox; do
  status="$(dpkg-query -W -f='${db:Status-Abbrev}' "$p" 2>/dev/null || true)"
  [ "${status:0:2}" = "ii" ] || need="$need $p"
done
if [ -n "$need" ]; then
  as_root=()
  [ "$(id -u)" -eq 0 ] || as_root=(sudo)
  echo "peers: installing$need" >&2
  "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  # shellcheck disable=SC2086
  "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
      --no-install-recommends $need
fi

echo "peers: building peer_comparison (Release) in $build_dir" >&2
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPOINCARE_BUILD_TESTS=ON \
      -DPOINCARE_BUILD_BENCHMARKS=ON -DPOINCARE_BUILD_EXAMPLES=OFF >/dev/null
cmake --build "$build_dir" -j "$jobs" --target peer_comparison >&2
cpp="$build_dir/tests/benchmarks/peer_comparison"
py=/usr/bin/python3
octave_cmd=(octave --no-gui --no-window-system --quiet --norc)

mkdir -p "$out"
out="$(cd "$out" && pwd)"  # absolute: Octave runs from this folder
if [ "$quick" = 1 ]; then r_cpp=3; r_py=1; r_oct=1; else r_cpp=7; r_py=3; r_oct=2; fi

uptime > "$out/load_before.txt"
echo "peers: coupled hoppers (C++)" >&2
"$cpp" hoppers --repeats "$r_cpp" --events "$out/bottoms_poincare.csv" > "$out/hoppers_cpp.json"
echo "peers: coupled hoppers (SciPy)" >&2
"$py" "$here/hoppers_scipy.py" simulate --repeats "$r_py" --events "$out/bottoms_scipy.csv" \
    > "$out/hoppers_scipy.json"
echo "peers: coupled hoppers, reference (SciPy DOP853, tolerances 3e-14)" >&2
"$py" "$here/hoppers_scipy.py" simulate --repeats 1 --method DOP853 --tolerance 3e-14 \
    --events "$out/bottoms_reference.csv" > "$out/hoppers_reference.json"
echo "peers: coupled hoppers (Octave, its own event location)" >&2
(cd "$here" && "${octave_cmd[@]}" hoppers_ode45.m 100 "$r_oct" "$out/bottoms_octave.csv" plain) \
    2>/dev/null | grep '^{' > "$out/hoppers_octave.json"
if [ "$quick" = 0 ]; then
  echo "peers: coupled hoppers (Octave, events polished to 1e-12 s)" >&2
  (cd "$here" && "${octave_cmd[@]}" hoppers_ode45.m 100 1 "$out/bottoms_octave_polished.csv" polished) \
      2>/dev/null | grep '^{' > "$out/hoppers_octave_polished.json"
fi
echo "peers: coupled hoppers, second C++ run (the ratios use the faster of the two)" >&2
"$cpp" hoppers --repeats "$r_cpp" > "$out/hoppers_cpp_2.json"
echo "peers: limit cycle (C++, SciPy)" >&2
"$cpp" limit-cycle --repeats "$r_cpp" > "$out/limit_cycle_cpp.json"
"$py" "$here/hoppers_scipy.py" limit-cycle --repeats 1 > "$out/limit_cycle_scipy.json"
"$cpp" limit-cycle --repeats "$r_cpp" > "$out/limit_cycle_cpp_2.json"
echo "peers: SemiQuad walker (C++)" >&2
"$cpp" walker --repeats "$r_cpp" --events "$out/walker_events.csv" > "$out/walker.json"
echo "peers: rings of oscillators (C++)" >&2
"$cpp" ring --repeats "$r_cpp" > "$out/ring.json"
echo "peers: rings from 2 to 4000 blocks, the scaling figure" >&2
"$cpp" ring --repeats "$r_cpp" --sizes 1,2,5,10,20,50,100,200,500,1000,2000 \
    > "$out/ring_scaling.json"
"$py" "$here/plot_ring_scaling.py" "$out/ring_scaling.json" "$out/ring_scaling.svg" \
    > "$out/ring_scaling.txt"
echo "peers: integrators (hoppers with DP5 and DOP853, SciPy DOP853, the stiff DC motor)" >&2
"$cpp" hoppers --repeats "$r_cpp" --scheme dp5 --events "$out/bottoms_poincare_dp5.csv" \
    > "$out/hoppers_cpp_dp5.json"
"$cpp" hoppers --repeats "$r_cpp" --scheme dop853 --events "$out/bottoms_poincare_dop853.csv" \
    > "$out/hoppers_cpp_dop853.json"
"$cpp" hoppers --repeats "$r_cpp" --scheme dop853 --guard-samples 8 \
    --events "$out/bottoms_poincare_dop853_8.csv" > "$out/hoppers_cpp_dop853_8.json"
"$py" "$here/hoppers_scipy.py" simulate --repeats "$r_py" --method DOP853 --tolerance 1e-12 \
    --atol 1e-14 --events "$out/bottoms_scipy_dop853.csv" > "$out/hoppers_scipy_dop853.json"
"$cpp" limit-cycle --repeats "$r_cpp" --scheme dp5 > "$out/limit_cycle_cpp_dp5.json"
"$cpp" limit-cycle --repeats "$r_cpp" --scheme dop853 > "$out/limit_cycle_cpp_dop853.json"
"$cpp" limit-cycle --repeats "$r_cpp" --scheme dop853 --guard-samples 8 \
    > "$out/limit_cycle_cpp_dop853_8.json"
"$py" "$here/hoppers_scipy.py" limit-cycle --repeats 1 --method DOP853 --tolerance 1e-12 \
    --atol 1e-14 > "$out/limit_cycle_scipy_dop853.json"
"$cpp" dc-motor --repeats "$r_cpp" --scheme radau5 > "$out/dc_motor_cpp_radau5.json"
"$cpp" dc-motor --repeats "$r_cpp" --scheme dop853 > "$out/dc_motor_cpp_dop853.json"
"$py" "$here/stiff_scipy.py" --repeats "$r_py" --methods Radau,DOP853 > "$out/dc_motor_scipy.json"
uptime > "$out/load_after.txt"

"$py" "$here/make_table.py" "$out"
echo
"$py" "$here/integrator_table.py" "$out"
