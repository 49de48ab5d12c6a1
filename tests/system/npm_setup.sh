#!/usr/bin/env bash
# Test setup: installs the npm packages the Node cross-checks use into the build tree (once):
#   @mcap/core                          the reference MCAP reader (mcap_crosscheck.mjs)
#   @foxglove/rosmsg, rosmsg2-serialization, ros2idl-parser
#                                       Foxglove's decoder chain (mcap_decode_check.mjs,
#                                       tools/ros2_msgs/test/ros2_msgs_crosscheck.mjs)
#   @foxglove/ws-protocol, ws           Foxglove's own WebSocket client (foxglove_client_test.mjs)
#   npm_setup.sh BUILD_DIR/npm
set -euo pipefail
dir=$(readlink -m "$1")
packages=(@mcap/core@2.2.2 @foxglove/rosmsg@5.0.5 @foxglove/rosmsg2-serialization@3.1.0
          @foxglove/ros2idl-parser@0.3.5 @foxglove/ws-protocol@0.8.0 ws@8.23.4)
missing=0
for p in "${packages[@]}"; do
  name=${p%@*}
  want=${p##*@}
  have=$(node -p 'require(process.argv[1]).version' "$dir/node_modules/$name/package.json" 2>/dev/null || true)
  case "$have" in "$want"|"$want".*) ;; *) missing=1 ;; esac
done
if [ "$missing" = 0 ]; then
  echo "npm_setup: ${packages[*]} already in $dir"
  exit 0
fi
command -v npm >/dev/null || { echo "npm_setup: npm is not installed (Debian: nodejs npm)"; exit 1; }
mkdir -p "$dir"
npm install --prefix "$dir" --no-audit --no-fund --no-save "${packages[@]}"
