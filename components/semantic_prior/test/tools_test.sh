#!/bin/sh
# The data tools as a user runs them: the generator is deterministic for a seed (two runs,
# identical files), a bad command line or a malformed file exits 2 with a message naming the
# file and line, and semantic_ground_truth recomputes a scene's priors from its files.
#   tools_test.sh GENERATE GROUND_TRUTH
set -eu
generate=$1 ground_truth=$2
dir=$(mktemp -d /tmp/harc_semantic_tools.XXXXXX)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$generate" --out "$dir/a" --scenes 2 --seed 7 --size 96 --duration 60 --unlabelled 2 >/dev/null
"$generate" --out "$dir/b" --scenes 2 --seed 7 --size 96 --duration 60 --unlabelled 2 >/dev/null
"$generate" --out "$dir/c" --scenes 2 --seed 8 --size 96 --duration 60 >/dev/null
diff -r "$dir/a" "$dir/b" >/dev/null || fail "two runs with seed 7 differ"
cmp -s "$dir/a/scene_000_grid_blocks/annotations.txt" "$dir/c/scene_000_grid_blocks/annotations.txt" &&
  fail "seeds 7 and 8 gave the same annotations"
for f in map.yaml map.png annotations.txt scale.yaml occupancy.npy stop.npy speed.npy mask.npy \
         occupancy.png stop.png speed.png preview.png; do
  [ -s "$dir/a/scene_001_quad/$f" ] || fail "scene_001_quad/$f missing"
done
[ -s "$dir/a/unlabelled/map_00001.png" ] || fail "unlabelled map missing"
grep -q "layout: quad" "$dir/a/index.yaml" || fail "index.yaml lacks the quad scene"

# The priors recomputed from the files equal the generator's.
cp "$dir/a/scene_001_quad/occupancy.npy" "$dir/occupancy.npy"
"$ground_truth" --scene "$dir/a/scene_001_quad" >/dev/null
cmp -s "$dir/occupancy.npy" "$dir/a/scene_001_quad/occupancy.npy" || fail "recomputed priors differ"

status() { set +e; "$@" >"$dir/out" 2>&1; s=$?; set -e; echo $s; }
[ "$(status "$generate" --out "$dir/x" --bogus 1)" = 2 ] || fail "unknown option: not exit 2"
[ "$(status "$generate" --out "$dir/x" --size 10)" = 2 ] || fail "bad size: not exit 2"
[ "$(status "$ground_truth")" = 2 ] || fail "missing --scene: not exit 2"
echo '0 1 2 3 4 5 0 0 "Pedestrian"' >> "$dir/a/scene_000_grid_blocks/annotations.txt"
lines=$(wc -l < "$dir/a/scene_000_grid_blocks/annotations.txt")
[ "$(status "$ground_truth" --scene "$dir/a/scene_000_grid_blocks")" = 2 ] || fail "bad line: not exit 2"
grep -q "annotations.txt:$lines: 9 columns" "$dir/out" || fail "no file:line in: $(cat "$dir/out")"
echo "ok"
