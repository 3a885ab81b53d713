#!/usr/bin/env bash
# Regenerate the renderer's reference images tests/reference/render_*.png from the hand-made
# states in tests/render/test_images.c. Look at every image before committing it:
#   git diff --stat tests/reference; then open the PNGs.
# Environment: BUILD_DIR (default build).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)" --target test_images
mkdir -p tests/reference
"$BUILD_DIR/tests/render/test_images" tests/reference "$BUILD_DIR/tests/render/images" --update
echo "update-references: now look at tests/reference/render_*.png before committing them"
