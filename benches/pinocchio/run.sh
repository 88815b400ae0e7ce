#!/bin/sh
# Pinocchio's aba, rnea and crba (C++, -O3 -march=native) beside kinodyn's generated
# C and Rust of the same trees, in one sitting.
#
#   benches/pinocchio/run.sh [PYTHON]
#
# PYTHON (default python3) must import pinocchio and example_robot_data
# (pip install pin example-robot-data-loaders cmeel-eigen, in a venv): its
# site-packages/cmeel.prefix gives Pinocchio's and Eigen's headers. Without them the
# C++ harness is skipped and only the cargo bench runs. Builds into
# target/pinocchio-bench.
set -eu
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
PY=${1:-python3}
OUT="$ROOT/target/pinocchio-bench"
mkdir -p "$OUT"
echo "load before: $(cat /proc/loadavg 2>/dev/null || uptime)"
PREFIX=$("$PY" -c '
import os, pinocchio
d = os.path.dirname(pinocchio.__file__)
while d != "/" and not os.path.isdir(os.path.join(d, "include", "pinocchio")):
    d = os.path.dirname(d)
print(d)' 2>/dev/null || true)
if [ -n "$PREFIX" ] && [ -f "$PREFIX/include/pinocchio/algorithm/aba.hpp" ] && [ -d "$PREFIX/include/eigen3" ]; then
  "$PY" "$ROOT/benches/pinocchio/dump_models.py" "$OUT"
  GEN="$ROOT/crates/kinodyn/benches/generated"
  cc -O3 -march=native -c "$GEN/ur5_dynamics.c" -o "$OUT/ur5.o"
  cc -O3 -march=native -c "$GEN/panda_dynamics.c" -o "$OUT/panda.o"
  if [ ! -x "$OUT/bench" ] || [ "$ROOT/benches/pinocchio/bench.cpp" -nt "$OUT/bench" ] \
     || [ "$GEN/ur5_dynamics.c" -nt "$OUT/bench" ] || [ "$GEN/panda_dynamics.c" -nt "$OUT/bench" ]; then
    c++ -std=c++17 -O3 -march=native -DNDEBUG -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12 -I"$PREFIX/include" -I"$PREFIX/include/eigen3" \
      "$ROOT/benches/pinocchio/bench.cpp" "$OUT/ur5.o" "$OUT/panda.o" -o "$OUT/bench"
  fi
  "$OUT/bench" "$OUT"
else
  echo "Pinocchio's headers not found through $PY: C++ harness skipped"
fi
(cd "$ROOT" && cargo bench -p kinodyn --bench unrolled)
echo "load after: $(cat /proc/loadavg 2>/dev/null || uptime)"
