#!/usr/bin/env bash
# Install the package with its test dependencies, then run every check and test:
# formatting and lints (cargo fmt, clippy, ruff), the Rust tests, the Python tests and the docs.
set -euo pipefail
cd "$(dirname "$0")/.."

rustup component add rustfmt clippy >/dev/null 2>&1 || true
# The HTML view's test renders the page in a headless Chromium.
command -v chromium >/dev/null || (apt-get update -qq && apt-get install -y -qq chromium >/dev/null)
python3 -m pip install --quiet --disable-pip-version-check -e '.[test]'

cargo fmt --all -- --check
cargo clippy --workspace --all-targets --quiet -- -D warnings
cargo test --workspace --quiet
# Fuzz the solver's entry point (robot constructor, pose check, direct problem) for a minute with
# libFuzzer on nightly; a panic, a non-finite solution or an input slower than 120 s fails the
# script and leaves the input in fuzz/artifacts/solve/. A longer search:
#   cargo +nightly fuzz run -s none solve -- -max_total_time=3600 -timeout=120 -max_len=256
[[ "$(rustup toolchain list)" == *nightly* ]] || rustup toolchain install nightly --profile minimal
command -v cargo-fuzz >/dev/null || cargo install --locked cargo-fuzz
cargo fmt --manifest-path fuzz/Cargo.toml -- --check
cargo +nightly fuzz run -s none solve -- -runs=2000 -max_total_time=60 -timeout=120 -max_len=128
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet
ruff check conftest.py python tests benches docs/hooks examples scripts
ruff format --check conftest.py python tests benches docs/hooks examples scripts
CABLESTATICS_NO_SKIP=1 python3 -m pytest -q
# The documentation site (mkdocs.yml), built strictly: a warning fails the build.
python3 -m mkdocs build --strict --quiet --site-dir "$(mktemp -d)"
