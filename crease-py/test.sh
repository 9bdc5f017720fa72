#!/usr/bin/env bash
# The Python tests: builds the extension, puts it in a virtual environment and runs the pytest
# suite.
#
# Run from anywhere, after `cargo test --workspace` (which builds target/debug/crease, the
# command line the tests compare against). The environment is target/py-venv (or $CREASE_VENV):
# created on first use, with numpy, pytest and trimesh from PyPI.
#
# The extension is built by cargo over the same package set and targets as `cargo test
# --workspace` (`--workspace --lib --tests`), so every dependency and the crease library itself
# are the artifacts that command already compiled, and only PyO3, the numpy bindings and
# crease-py are new. `maturin develop` resolves crease-py's dependency features on its own,
# which differ from the workspace's (the test-only dependencies turn on features of shared
# ones), and so compiled faer and crease a second time: 4.5 of this script's 7.8 minutes on
# 2 cores. `PYO3_BUILD_EXTENSION_MODULE` (what maturin sets) leaves libpython unlinked, as an
# extension module must. The built library is then installed the way `maturin develop`
# installs a mixed Rust/Python project in editable mode: copied next to the Python sources
# (crease-py/py_src/crease/_crease.abi3.so, ignored by git) with a .pth file naming py_src.
# Wheels for users are built by maturin (README, "Python").
#
# The cross-checks need the command line: with CREASE_REQUIRE_CLI set, a missing
# target/debug/crease fails them instead of skipping them.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
venv="${CREASE_VENV:-$root/target/py-venv}"
start=$(date +%s)
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
py="$venv/bin/python"
"$py" -m pip install --quiet --disable-pip-version-check numpy pytest trimesh
# The extension module, and the command line for the cross-checks (both no-ops when up to date).
PYO3_PYTHON="$py" PYO3_BUILD_EXTENSION_MODULE=1 cargo build --quiet --workspace --lib --tests
case "$(uname -s)" in
    Darwin) built="$root/target/debug/lib_crease.dylib" ;;
    *) built="$root/target/debug/lib_crease.so" ;;
esac
if [ ! -f "$built" ]; then
    echo "crease-py/test.sh: cargo did not produce $built" >&2
    exit 1
fi
cp "$built" "$root/crease-py/py_src/crease/_crease.abi3.so.tmp"
mv "$root/crease-py/py_src/crease/_crease.abi3.so.tmp" "$root/crease-py/py_src/crease/_crease.abi3.so"
site="$("$py" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')"
# A package installed earlier by `maturin develop` or pip would shadow the .pth path.
"$py" -m pip uninstall --quiet --disable-pip-version-check -y crease >/dev/null 2>&1 || true
echo "$root/crease-py/py_src" > "$site/crease-dev.pth"
status=0
CREASE_REQUIRE_CLI=1 "$py" -m pytest crease-py/tests -q -p no:cacheprovider || status=$?
echo "python tests: $(( $(date +%s) - start )) s"
# pytest exits 5 when it collected no test: that is a failure here, not a pass.
if [ "$status" -eq 5 ]; then
    echo "crease-py/test.sh: pytest collected no test" >&2
fi
exit "$status"
