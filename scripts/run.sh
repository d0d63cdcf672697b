#!/usr/bin/env bash
# The main job: set up, build every FMU into target/fmu/, fly PointMass with
# fmpy (trimmed cruise, 1000 m climb, 90 degree turn) and write
# out/pointmass_flight.csv and out/pointmass_flight.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
source scripts/env.sh
cargo run --release -q -p fmu-export -- build --all
python scripts/fly_pointmass.py --fmu "$FMU_DIR/PointMass.fmu" --out out
