# Sourced by the scripts: puts the pinned tools on PATH (see scripts/setup).
FLEXARM_TOOLS="${FLEXARM_TOOLS:-$HOME/.cache/flexarm-tools}"
export FLEXARM_TOOLS
export PATH="$FLEXARM_TOOLS/node_modules/.bin:$HOME/.cargo/bin:$PATH"
export NODE_PATH="$FLEXARM_TOOLS/node_modules"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$HOME/.cache/flexarm-target}"
