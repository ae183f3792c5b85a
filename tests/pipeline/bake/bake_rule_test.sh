#!/usr/bin/env bash
# cmake/TrilliumArchive.cmake's trillium_add_archive in a project of its own (Ninja): the first
# build bakes the object and the light and validates them, and fans a second copy out into 4
# shards merged to the single bake's bytes; a build with no change does no work;
# touching the mesh re-bakes the object only, touching the map re-runs the light only, touching
# a file nothing reads does nothing; and the archive is the same bytes after the re-bake and when
# the project is built from another directory.
#   bake_rule_test.sh SOURCE_DIR TRILLIUM TRILLIUM_VALIDATE
set -euo pipefail
src="$1" trillium="$2" validate="$3"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

mkdir -p "$tmp/project/scene"
cat > "$tmp/project/scene/box.obj" <<'OBJ'
v -0.5 0 -0.5
v 0.5 0 -0.5
v 0.5 0 0.5
v -0.5 0 0.5
v -0.5 1 -0.5
v 0.5 1 -0.5
v 0.5 1 0.5
v -0.5 1 0.5
f 1 2 3 4
f 8 7 6 5
f 1 5 6 2
f 2 6 7 3
f 3 7 8 4
f 4 8 5 1
OBJ
"$trillium" generate sun-sky -o "$tmp/project/scene/sky.exr" --size 64 -q
cat > "$tmp/project/scene/scene.json" <<'JSON'
{"meshes": [{"file": "box.obj", "material": "clay"}],
 "materials": {"clay": {"type": "lambert", "albedo": [0.8, 0.8, 0.8]},
               "floor": {"type": "lambert", "albedo": [0.5, 0.5, 0.5]}},
 "ground": {"height": 0.0, "half_size": 10.0, "material": "floor"},
 "camera": {"position": [2, 2, 3], "target": [0, 0.5, 0], "up": [0, 1, 0], "fov_y_deg": 40},
 "image": {"width": 32, "height": 32},
 "environment": {"file": "sky.exr"}}
JSON
echo "not an input" > "$tmp/project/scene/notes.txt"
cat > "$tmp/project/CMakeLists.txt" <<CMAKE
cmake_minimum_required(VERSION 3.25)
project(bake_rule NONE)
include("$src/cmake/TrilliumArchive.cmake")
trillium_add_archive(box SCENE scene/scene.json OUTPUT box.glb
  BAKE_ARGS --level 2 --dense 1 --atlas-res 32 --views 2 --rays-per-side 1
  LIGHT scene/sky.exr LIGHT_OUTPUT sky.glb LIGHT_ARGS --strategy lookup --lookup-size 16
  VALIDATE)
trillium_add_archive(box4 SCENE scene/scene.json OUTPUT box4.glb SHARDS 4
  BAKE_ARGS --level 2 --dense 1 --atlas-res 32 --views 2 --rays-per-side 1)
CMAKE

configure() {
  cmake -S "$1" -B "$2" -G Ninja -DTRILLIUM_EXECUTABLE="$trillium" \
    -DTRILLIUM_VALIDATE_EXECUTABLE="$validate" > "$2.configure.log" 2>&1 ||
    { cat "$2.configure.log" >&2; fail "configure $1"; }
}
build() { cmake --build "$1" 2>&1; }

configure "$tmp/project" "$tmp/build"
out="$(build "$tmp/build")" || { echo "$out" >&2; fail "first build"; }
[ -f "$tmp/build/box.glb" ] && [ -f "$tmp/build/sky.glb" ] || fail "no archives after the first build"
grep -q "box.obj" "$tmp/build/box.glb.d" || fail "the bake's depfile does not list the mesh"
grep -q "scene.json" "$tmp/build/box.glb.d" || fail "the bake's depfile does not list the scene"
grep -q "sky.exr" "$tmp/build/sky.glb.d" || fail "the light's depfile does not list the map"
first="$(sha256sum < "$tmp/build/box.glb")"
[ -f "$tmp/build/box4.glb.shard-3-of-4.glb" ] || fail "no fourth shard step"
[ "$(sha256sum < "$tmp/build/box4.glb")" = "$first" ] ||
  fail "the 4-shard fan-out merged to other bytes than the single bake"

start=$(date +%s%N)
out="$(build "$tmp/build")"
noop_ms=$(( ($(date +%s%N) - start) / 1000000 ))
grep -q "no work to do" <<< "$out" || { echo "$out" >&2; fail "a build with no change did work"; }

touch "$tmp/project/scene/notes.txt"
out="$(build "$tmp/build")"
grep -q "no work to do" <<< "$out" || { echo "$out" >&2; fail "touching an unread file rebuilt"; }

touch "$tmp/project/scene/box.obj"
start=$(date +%s%N)
out="$(build "$tmp/build")"
ms=$(( ($(date +%s%N) - start) / 1000000 ))
grep -q "trillium bake" <<< "$out" || { echo "$out" >&2; fail "touching the mesh did not re-bake"; }
[ "$(grep -c "(shard " <<< "$out")" = 4 ] || { echo "$out" >&2; fail "not every shard re-baked"; }
grep -q "trillium light" <<< "$out" && { echo "$out" >&2; fail "touching the mesh re-ran the light"; }
[ "$(sha256sum < "$tmp/build/box.glb")" = "$first" ] || fail "the re-bake changed the bytes"

touch "$tmp/project/scene/sky.exr"
out="$(build "$tmp/build")"
grep -q "trillium light" <<< "$out" || { echo "$out" >&2; fail "touching the map did not re-run the light"; }
grep -q "trillium bake" <<< "$out" && { echo "$out" >&2; fail "touching the map re-baked (--level and a budget are given)"; }

# Another checkout, nested elsewhere: the same bytes.
mkdir -p "$tmp/elsewhere/deeper"
cp -r "$tmp/project" "$tmp/elsewhere/deeper/project"
configure "$tmp/elsewhere/deeper/project" "$tmp/elsewhere/build"
build "$tmp/elsewhere/build" > /dev/null || fail "build in the second checkout"
[ "$(sha256sum < "$tmp/elsewhere/build/box.glb")" = "$first" ] ||
  fail "the same scene in another directory gives other bytes"
echo "bake rule: 4 shards merge to the single bake's bytes; no-op build does nothing (${noop_ms} ms); touched mesh re-bakes in ${ms} ms to the same bytes; the light and an unread file are left alone; another checkout gives the same bytes"
