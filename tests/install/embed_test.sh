#!/usr/bin/env bash
# samples/embed/ against an installed Trillium, on llvmpipe:
#   - cmake --install into a temporary prefix; samples/embed/ configured and built against that
#     prefix alone (find_package(Trillium CONFIG COMPONENTS format runtime)), linking no GLFW
#     (the program brings its own EGL context; Trillium::runtime brings none);
#   - a small scene baked with the installed tools (trillium generate sphere-box, bake, light);
#   - trillium-embed renders it with its own glm matrices into its own framebuffer, and
#     trillium-player --headless renders it with the same camera (--camera, --size): the two
#     images agree to a relative MSE <= 1e-6 (trillium compare, background included);
#   - README.md's embedding snippet is the sample's code between its [embed-snippet] markers.
#   embed_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$1" src="$2"
# shellcheck source=tests/install/install_prefix.sh
source "$(dirname "${BASH_SOURCE[0]}")/install_prefix.sh"
size=96x72 camera=1.6,1.2,2.4,0,0.35,0,40

[ -f "$prefix/include/trillium/runtime/embed/trillium_view.h" ] || fail "trillium_view.h is not installed"

cmake -S "$src/samples/embed" -B "$tmp/embed" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
  > "$tmp/configure.log" 2>&1 || { cat "$tmp/configure.log" >&2; fail "configure samples/embed"; }
cmake --build "$tmp/embed" > "$tmp/build.log" 2>&1 ||
  { cat "$tmp/build.log" >&2; fail "build samples/embed"; }
libs="$(ldd "$tmp/embed/trillium-embed")"
grep -qi "glfw" <<< "$libs" && fail "trillium-embed links GLFW"
grep "LINK_LIBRARIES" "$tmp/embed/build.ninja" | grep -qi "glfw" &&
  fail "trillium-embed's link line names GLFW"

bin="$prefix/bin"
"$bin/trillium" generate sphere-box -o "$tmp/scene" -q
"$bin/trillium" bake "$tmp/scene/scene.json" -o "$tmp/object.glb" --level 1 --dense 1 \
  --atlas-res 32 --views 2 --rays-per-side 1 -q > "$tmp/bake.log" 2>&1 ||
  { cat "$tmp/bake.log" >&2; fail "trillium bake"; }
"$bin/trillium" light "sun:0.3,1,0.4,10,20,0.5" -o "$tmp/light.glb" --strategy both --lookup-size 32 -q

"$tmp/embed/trillium-embed" "$tmp/object.glb" "$tmp/light.glb" "$tmp/embed.exr" "$size" "$camera" \
  > "$tmp/embed.log" 2>&1 || { cat "$tmp/embed.log" >&2; fail "trillium-embed"; }
"$bin/trillium-player" "$tmp/object.glb" --light "$tmp/light.glb" --headless -q --size "$size" \
  --camera "$camera" --out "$tmp/player.exr" || fail "trillium-player"
report="$("$bin/trillium" compare "$tmp/embed.exr" "$tmp/player.exr" --include-background --json)" ||
  fail "trillium compare"
relmse="$(python3 -c 'import json, sys; print(json.load(sys.stdin)["relmse"])' <<< "$report")"
awk -v e="$relmse" 'BEGIN { exit !(e <= 1e-6) }' ||
  fail "trillium-embed's image is off the player's: relative MSE $relmse > 1e-6"
pixels="$(python3 -c 'import json, sys; print(json.load(sys.stdin)["pixels"])' <<< "$report")"

# The README's snippet, line for line, is the code this test built and ran.
sed -n '/\[embed-snippet\]/,/\[embed-snippet\]/p' "$src/samples/embed/embed.cpp" | sed '1d;$d' \
  | sed 's/^  //' > "$tmp/snippet.cpp"
[ "$(wc -l < "$tmp/snippet.cpp")" -gt 5 ] || fail "no [embed-snippet] in samples/embed/embed.cpp"
python3 - "$src/README.md" "$tmp/snippet.cpp" <<'PY' || fail "README.md's embedding snippet differs from samples/embed/embed.cpp"
import sys
readme, snippet = open(sys.argv[1]).read(), open(sys.argv[2]).read()
sys.exit(0 if snippet in readme else 1)
PY

echo "samples/embed built against the prefix (no GLFW) and matches trillium-player: relative MSE $relmse ($pixels pixels compared)"
