#!/usr/bin/env bash
# Test setup: installs the pinned npm packages the cross-checks run under Node into the build
# tree (once): @mcap/core (MCAP reader) and Foxglove's own WebSocket client, decoders and the
# `ws` WebSocket implementation (foxglove_bridge's client test).
#   npm_setup.sh BUILD_DIR/npm
set -euo pipefail
dir=$1
packages=(@mcap/core@2 @foxglove/ws-protocol@0.8.0 ws@8.23.4
          @foxglove/rosmsg2-serialization@3.1.0 @foxglove/ros2idl-parser@0.3.5)
missing=0
for p in @mcap/core @foxglove/ws-protocol ws @foxglove/rosmsg2-serialization @foxglove/ros2idl-parser; do
  [ -f "$dir/node_modules/$p/package.json" ] || missing=1
done
if [ $missing -eq 0 ]; then
  echo "npm_setup: packages already in $dir"
  exit 0
fi
command -v npm >/dev/null || { echo "npm_setup: npm is not installed (Debian: nodejs npm)"; exit 1; }
mkdir -p "$dir"
npm install --prefix "$dir" --no-audit --no-fund --no-save "${packages[@]}"
