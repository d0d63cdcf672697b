# Sourced by the entry scripts: the venv's python (and ziglang's zig through
# `python3 -m ziglang`, which cargo-zigbuild uses) first on PATH.
REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export PATH="$REPO/.venv/bin:$HOME/.cargo/bin:$PATH"
export FMU_DIR="${FMU_DIR:-$REPO/target/fmu}"
