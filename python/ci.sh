#!/usr/bin/env bash
# The Python package's CI step (.ci/run calls it right after `cargo test --locked`): a venv with
# maturin, pytest and polars from PyPI, the extension built in the dev profile into the same
# target directory as `cargo test`, with its feature set (`ci-reuse`: python/Cargo.toml), so that
# polars and every other dependency are reused, not rebuilt; then the pytest suite, which compares
# with the CLI binary `cargo test` left there.
set -euo pipefail
cd "$(dirname "$0")/.."
target="${CARGO_TARGET_DIR:-target}"
venv="${AXLELIFE_VENV:-$target/py-venv}"
start=$SECONDS
"${PYTHON:-python3}" -m venv "$venv"
"$venv/bin/pip" install --quiet --disable-pip-version-check "maturin>=1.5,<2" "pytest>=7" "polars>=1.0"
VIRTUAL_ENV="$(cd "$venv" && pwd)" PATH="$venv/bin:$PATH" \
    "$venv/bin/maturin" develop --locked --features ci-reuse --manifest-path python/Cargo.toml
echo "python: venv and extension in $((SECONDS - start)) s"
AXLELIFE_BIN="$target/debug/axlelife" "$venv/bin/python" -m pytest python/tests -q -p no:cacheprovider
echo "python: done in $((SECONDS - start)) s"
