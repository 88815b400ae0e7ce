#!/usr/bin/env bash
# Wall time of `kinodyn steer` (best of 5 runs, process start and model parsing
# included): shooting for a car with one trailer, and for the rear-wheel-drive car
# beside its analytic planners on the same goal. Run from the repository root after
# `cargo build --release -p kinodyn-cli`.
set -euo pipefail
K=${KINODYN:-target/release/kinodyn}
TRAILER=crates/kinodyn/tests/data/models/car_trailer.toml
best() {
  local b=999
  for _ in 1 2 3 4 5; do
    local s e
    s=$(date +%s.%N)
    "$@" > /dev/null
    e=$(date +%s.%N)
    b=$(python3 -c "print(min($b, $e - $s))")
  done
  printf '%.1f ms\n' "$(python3 -c "print($b * 1000)")"
}
echo "shooting, car with one trailer, to (1.5, 0.3, 0.1, 0, 0.1): $(best "$K" steer "$TRAILER" --from 0,0,0,0,0 --to 1.5,0.3,0.1,0,0.1 --coordinate-max phi=1)"
for m in shooting reeds-shepp dubins sinusoids; do
  echo "$m, car_rwd, to (3, 1, 0.5): $(best "$K" steer car_rwd --from 0,0,0 --to 3,1,0.5 --method "$m")"
done
echo "kinodyn models (process start alone): $(best "$K" models)"
