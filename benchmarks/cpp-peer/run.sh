#!/usr/bin/env bash
# samara's 20-s baseline against the hand-written C++ peer (peer.cpp, Boost.Odeint RKF78), at
# equal error. Builds both, checks that they compute the same right-hand side and endpoint,
# times interleaved rounds (the two processes alternating) and prints the table.
#
#   benchmarks/cpp-peer/run.sh [ROUNDS] [FLIGHTS_PER_ROUND]     (defaults 15 and 3)
#   CALLGRIND=0 skips the instruction counts (valgrind).
#
# Needs g++ and Boost.Odeint's headers (Debian: apt-get install -y libboost-dev); installs
# nothing. Output goes to target/cpp-peer/.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="$root/target/cpp-peer"
rounds="${1:-15}"
k="${2:-3}"
mkdir -p "$out"

if [ ! -f /usr/include/boost/numeric/odeint.hpp ]; then
  echo "Boost.Odeint headers missing: install them with 'apt-get install -y libboost-dev'" >&2
  exit 1
fi
command -v g++ > /dev/null || { echo "g++ missing" >&2; exit 1; }

cd "$root"
cargo build --release -q -p samara --example peer_compare
sam="$root/target/release/examples/peer_compare"

# the committed header must be what samara's baseline preset gives today
"$sam" header > "$out/baseline_data.hpp"
if ! cmp -s "$out/baseline_data.hpp" "$here/baseline_data.hpp"; then
  echo "baseline_data.hpp is stale: regenerate it with" >&2
  echo "  cargo run --release -p samara --example peer_compare -- header > $here/baseline_data.hpp" >&2
  exit 1
fi

flags=(-O3 -march=native -fno-math-errno -std=c++17)
g++ "${flags[@]}" "$here/peer.cpp" -o "$out/peer"
peer="$out/peer"
echo "g++ $(g++ -dumpfullversion) ${flags[*]}; $(rustc --version)"
grep -m1 "model name" /proc/cpuinfo || true

echo "== same right-hand side (1000 random autorotation-like states)"
"$sam" rhs 1000 2026 | "$peer" rhs

echo "== truth: samara DOP853 at rtol = atol = 1e-13; the peer at its tightest tolerances"
"$sam" endpoint dop853 1e-13 > "$out/truth.txt"
# the peer's tightest endpoint must agree with samara's truth (measured 2.6e-12 m)
"$peer" sweep "$out/truth.txt" 1 1e-13 1e-14 |
  awk '{print "peer-rkf78 tol", $3, "error vs truth", $8; if ($8 + 0 > 1e-10) bad = 1}
       END {if (bad) {print "the peer does not reach samara'"'"'s endpoint" > "/dev/stderr"; exit 1}}'

dop853=(1e-6 3e-7 1e-7 3e-8 1e-8 3e-9 1e-9 3e-10 1e-10 3e-11 1e-11 3e-12 1e-12 3e-13)
dopri5=(1e-6 1e-7 1e-8 1e-9 1e-10 1e-11)
rkf78=(3e-7 1e-7 3e-8 1e-8 3e-9 1e-9 3e-10 1e-10 3e-11 1e-11 3e-12 1e-12 3e-13 1e-13)

run_samara() {
  "$sam" sweep "$out/truth.txt" "$k" dop853 "${dop853[@]}"
  "$sam" sweep "$out/truth.txt" "$k" dopri5 "${dopri5[@]}"
}
run_peer() { "$peer" sweep "$out/truth.txt" "$k" "${rkf78[@]}"; }

echo "== $rounds interleaved rounds, $k flights per tolerance per round"
: > "$out/runs.txt"
for ((i = 0; i < rounds; i++)); do
  if ((i % 2 == 0)); then
    run_samara >> "$out/runs.txt"
    run_peer >> "$out/runs.txt"
  else
    run_peer >> "$out/runs.txt"
    run_samara >> "$out/runs.txt"
  fi
done

if [ "${CALLGRIND:-1}" != 0 ] && command -v valgrind > /dev/null; then
  echo "== instruction counts (callgrind; peer rebuilt with -mno-avx512f, which valgrind lacks)"
  g++ "${flags[@]}" -mno-avx512f "$here/peer.cpp" -o "$out/peer-noavx512"
  # instructions of one flight: a run of 2 flights minus a run of 1
  count() { # CODE TOL COMMAND... with @K@ in place of the flight count
    local code=$1 tol=$2
    shift 2
    local a b
    a=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null "${@/@K@/1}" 2>&1 |
      sed -n 's/.*Collected : \([0-9]*\).*/\1/p')
    b=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null "${@/@K@/2}" 2>&1 |
      sed -n 's/.*Collected : \([0-9]*\).*/\1/p')
    echo "instr $code $tol $((b - a))"
  }
  : > "$out/instr.txt"
  for t in 1e-6 1e-7 1e-8 1e-9 1e-10 1e-11 1e-12 3e-13; do
    count samara-dop853 "$t" "$sam" sweep "$out/truth.txt" @K@ dop853 "$t" >> "$out/instr.txt"
  done
  for t in 1e-7 1e-8 1e-9 1e-10 1e-11 1e-12 1e-13; do
    count peer-rkf78 "$t" "$out/peer-noavx512" sweep "$out/truth.txt" @K@ "$t" >> "$out/instr.txt"
  done
  "$sam" report "$out/runs.txt" "$out/instr.txt"
else
  "$sam" report "$out/runs.txt"
fi
