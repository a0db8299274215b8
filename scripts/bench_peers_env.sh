#!/usr/bin/env bash
# Creates the separate Python environment of the GPL peer benchmarks (benches/peer_bertini2.py).
#
# bertini2 is GPL: it is used for benchmarks only, it is never a dependency of cablestatics, and it
# is installed here, in its own virtual environment outside the package, never in the package's.
#
# Usage (from the repository root):
#   bash scripts/bench_peers_env.sh              # creates /tmp/cablestatics-peers-venv
#   PEERS_VENV=DIR bash scripts/bench_peers_env.sh
#   "${PEERS_VENV:-/tmp/cablestatics-peers-venv}/bin/python" benches/peer_bertini2.py
#
# The benchmark reads the stored start solutions from crates/cablestatics-core/data and the
# robot from examples/robots/table3.toml; it does not import cablestatics.
set -euo pipefail

VENV="${PEERS_VENV:-/tmp/cablestatics-peers-venv}"
PYTHON="${PYTHON:-python3}"
# The version measured; override with BERTINI2_VERSION=... to try another.
BERTINI2_VERSION="${BERTINI2_VERSION:-4.0.0}"

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
case "$(realpath -m "$VENV")/" in
    "$ROOT"/python/* | "$ROOT"/crates/*)
        echo "error: PEERS_VENV must not be inside the package ($VENV)" >&2
        exit 2
        ;;
esac

if [ ! -x "$VENV/bin/python" ]; then
    "$PYTHON" -m venv "$VENV"
fi
"$VENV/bin/python" -m pip install --quiet --upgrade pip
"$VENV/bin/python" -m pip install --quiet "bertini2==${BERTINI2_VERSION}" numpy
"$VENV/bin/python" - <<'PY'
import bertini
import numpy

print(f"bertini2 {getattr(bertini, '__version__', '?')} and numpy {numpy.__version__} ready in", end=" ")
PY
echo "$VENV"
