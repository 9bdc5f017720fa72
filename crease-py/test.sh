#!/usr/bin/env bash
# The Python tests: builds the extension into a virtual environment and runs the pytest suite.
#
# Run from anywhere, after `cargo test --workspace` (which builds target/debug/crease, the
# command line the tests compare against). The environment is target/py-venv (or $CREASE_VENV):
# created on first use, with maturin, numpy, pytest and trimesh from PyPI. The extension is built
# in the dev profile into the workspace's target directory, so the dependencies cargo compiled
# are reused rather than rebuilt in release (the crease library itself is compiled once more,
# without the command line's Cargo features). The cross-checks need the command line: with
# CREASE_REQUIRE_CLI set, a missing target/debug/crease fails them instead of skipping them.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
venv="${CREASE_VENV:-$root/target/py-venv}"
start=$(date +%s)
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
py="$venv/bin/python"
"$py" -m pip install --quiet --disable-pip-version-check maturin numpy pytest trimesh
# The command line for the cross-checks (a no-op when `cargo test --workspace` built it).
cargo build --quiet -p crease-cli
# `maturin develop` installs into the environment named by VIRTUAL_ENV.
VIRTUAL_ENV="$venv" PATH="$venv/bin:$PATH" \
    "$venv/bin/maturin" develop --quiet --manifest-path crease-py/Cargo.toml
status=0
CREASE_REQUIRE_CLI=1 "$py" -m pytest crease-py/tests -q -p no:cacheprovider || status=$?
echo "python tests: $(( $(date +%s) - start )) s"
# pytest exits 5 when it collected no test: that is a failure here, not a pass.
if [ "$status" -eq 5 ]; then
    echo "crease-py/test.sh: pytest collected no test" >&2
fi
exit "$status"
