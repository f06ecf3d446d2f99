#!/usr/bin/env bash
# Builds the web viewer into web/dist: the viewer crate for wasm32-unknown-unknown, then
# wasm-bindgen (the version in Cargo.lock, installed from crates.io if missing), then the page.
# Serve it with `deforma serve` (http://127.0.0.1:8000/).
set -euo pipefail
cd "$(dirname "$0")/.."
target_dir="${CARGO_TARGET_DIR:-target}"

rustup target add wasm32-unknown-unknown >/dev/null
want=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/[^0-9.]/, ""); print; exit }' Cargo.lock)
if [ -z "$want" ]; then
  echo "error: no wasm-bindgen in Cargo.lock" >&2
  exit 1
fi
have=$(wasm-bindgen --version 2>/dev/null | awk '{ print $2 }' || true)
if [ "$have" != "$want" ]; then
  echo "== installing wasm-bindgen-cli $want (found: ${have:-none})"
  cargo install wasm-bindgen-cli --version "$want"
fi

echo "== building the viewer for wasm32-unknown-unknown"
cargo build --release --lib -p deforma-viewer --target wasm32-unknown-unknown

echo "== wasm-bindgen"
rm -rf web/dist
mkdir -p web/dist/pkg
wasm-bindgen --target web --no-typescript --out-dir web/dist/pkg \
  "$target_dir/wasm32-unknown-unknown/release/deforma_viewer.wasm"
cp web/index.html web/dist/
ls -l web/dist web/dist/pkg
echo "built web/dist: run \`cargo run --release -- serve\` and open http://127.0.0.1:8000/"
