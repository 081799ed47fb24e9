#!/usr/bin/env bash
# The documentation site, built from docs/ and README.md into target/site/ (docs/site.md):
#
#   scripts/site.sh          then open target/site/index.html in a browser (no server needed)
#
# 1. the Rust API reference: `cargo doc --release --no-deps --workspace --lib`, warnings as
#    errors (a broken intra-doc link, a link to a private item, malformed HTML in a doc
#    comment), into cargo's target/doc/;
# 2. MkDocs (mkdocs.yml, in the project's .venv from requirements-test.txt) in strict mode: the
#    pages, the Python API reference from the package's stubs and docstrings (mkdocstrings),
#    the Rust reference copied under rust/ (scripts/mkdocs_hooks.py); every internal link and
#    anchor checked, and a page missing from the nav, an absolute link or a link to a file
#    outside the site, each an error (exit 1).
#
# ./test.sh runs it. It runs ./setup.sh first (MuJoCo's headers, for the crates' build scripts).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
./setup.sh
py=$(scripts/venv.sh)
RUSTDOCFLAGS="${RUSTDOCFLAGS:-} -D warnings" cargo doc --quiet --release --no-deps --workspace --lib
# mkdocs_hooks.py takes the Rust reference from here (cargo's target directory may be moved).
export GYRO_RIG_RUST_DOC="${CARGO_TARGET_DIR:-$PWD/target}/doc"
# MkDocs's own banner about its next major version says nothing about this site.
NO_MKDOCS_2_WARNING=1 "$(dirname "$py")/mkdocs" build --strict
echo "scripts/site.sh: the site is in target/site/: open target/site/index.html (search needs a server: python3 -m http.server -d target/site 8000)" >&2
