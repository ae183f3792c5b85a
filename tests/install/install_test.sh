#!/usr/bin/env bash
# cmake --install BUILD into a temporary prefix, then use only that prefix:
#   - the layout: tools (runnable, finding their Draco libraries in the prefix), libraries, the
#     CMake package and its version file, the bake rule, pkg-config; public headers in, private
#     ones (the parser's, the kernels') out, and one translation unit including every installed
#     header compiles against the prefix alone;
#   - find_package(Trillium CONFIG COMPONENTS format): a program reading and validating an
#     archive that the package's own trillium_add_archive baked;
#   - COMPONENTS format runtime: a CPU-evaluator frame of that archive, from a project whose
#     configuration found no Embree and no OpenSubdiv, and whose program links neither;
#   - pkg-config trillium-format: the reading program built by hand.
#   install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$1" src="$2"
# shellcheck source=tests/install/install_prefix.sh
source "$(dirname "${BASH_SOURCE[0]}")/install_prefix.sh"

for f in bin/trillium bin/trillium-validate bin/trillium-player \
         lib/cmake/Trillium/TrilliumConfig.cmake lib/cmake/Trillium/TrilliumConfigVersion.cmake \
         lib/cmake/Trillium/TrilliumTargets.cmake lib/cmake/Trillium/TrilliumArchive.cmake \
         lib/pkgconfig/trillium-format.pc lib/libtrillium_format_container.a \
         lib/libtrillium_format_draco.so include/trillium/format/container/archive_io.h \
         include/trillium/runtime/cpu/evaluator.h include/trillium/pipeline/bake/object_bake.h; do
  [ -f "$prefix/$f" ] || fail "$f is not installed"
done
for f in format/container/archive_parser.h format/container/json_schema.h \
         pipeline/import/gltf_import.h; do
  [ ! -e "$prefix/include/trillium/$f" ] || fail "the private header $f is installed"
done
[ -z "$(find "$prefix/include" -type f ! -name '*.h')" ] || fail "non-headers under include/"
"$prefix/bin/trillium" --help > /dev/null || fail "the installed trillium does not run"
libs="$(ldd "$prefix/bin/trillium")"  # (not piped into grep -q: pipefail would see SIGPIPE)
grep -q "=> $prefix/.*lib/libtrillium_format_draco.so" <<< "$libs" ||
  fail "the installed trillium does not find its Draco library in the prefix"

# Every installed header, in one translation unit, against the prefix alone.
( cd "$prefix/include/trillium" && find . -name '*.h' | sort | sed 's|^\./\(.*\)|#include "\1"|' ) \
  > "$tmp/all_headers.cpp"
headers=$(wc -l < "$tmp/all_headers.cpp")
c++ -std=c++20 -fsyntax-only -I"$prefix/include/trillium" -I/usr/include/embree3 \
  -I/usr/include/OpenEXR -I/usr/include/Imath "$tmp/all_headers.cpp" 2> "$tmp/headers.log" ||
  { head -20 "$tmp/headers.log" >&2; fail "the installed headers do not compile on their own"; }

# The scene the consumer bakes through the packaged rule.
"$prefix/bin/trillium" generate sphere-box -o "$tmp/scene" -q
"$prefix/bin/trillium" light "constant:1" -o "$tmp/light.glb" --strategy table -q

configure() {  # source build [cmake args...]
  local s="$1" b="$2"
  shift 2
  cmake -S "$s" -B "$b" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" "$@" > "$b.log" 2>&1 ||
    { cat "$b.log" >&2; fail "configure $b"; }
}
configure "$src/tests/install/consumer" "$tmp/format" -DCONSUMER_SCENE="$tmp/scene/scene.json"
cmake --build "$tmp/format" > "$tmp/format.build.log" 2>&1 ||
  { cat "$tmp/format.build.log" >&2; fail "build the format consumer"; }
grep -q "trillium bake" "$tmp/format.build.log" || fail "the packaged bake rule did not bake"
out="$("$tmp/format/read_archive" "$tmp/format/baked.glb")"
[[ "$out" == "primitives "*" level 1 errors 0" ]] || fail "read_archive printed '$out'"
grep -qi "embree" "$tmp/format/CMakeCache.txt" && fail "a format-only consumer looked for Embree"

configure "$src/tests/install/consumer" "$tmp/runtime" -DCONSUMER_RUNTIME=ON
cmake --build "$tmp/runtime" > "$tmp/runtime.build.log" 2>&1 ||
  { cat "$tmp/runtime.build.log" >&2; fail "build the runtime consumer"; }
grep -qiE "embree|opensubdiv|osdcpu" "$tmp/runtime/CMakeCache.txt" &&
  fail "a runtime consumer looked for Embree or OpenSubdiv"
libs="$(ldd "$tmp/runtime/render_archive")"
grep -qiE "embree|osd" <<< "$libs" && fail "the runtime consumer links Embree or OpenSubdiv"
grep -qiE "embree|osdcpu" "$tmp/runtime/build.ninja" && fail "the runtime consumer's link line names Embree or OpenSubdiv"
frame="$("$tmp/runtime/render_archive" "$tmp/format/baked.glb" "$tmp/light.glb" "$tmp/frame.exr")"
[[ "$frame" == "mean "*" coverage "* ]] || fail "render_archive printed '$frame'"
coverage="${frame##* }"
awk -v c="$coverage" 'BEGIN { exit !(c > 0.05) }' || fail "the frame covers nothing: $frame"

pc="PKG_CONFIG_PATH=$prefix/lib/pkgconfig"
flags="$(env "$pc" pkg-config --cflags --libs trillium-format)" || fail "pkg-config trillium-format"
# shellcheck disable=SC2086
c++ "$src/tests/install/consumer/read_archive.cpp" -o "$tmp/read_archive_pc" $flags ||
  fail "build read_archive with pkg-config's flags"
[ "$("$tmp/read_archive_pc" "$tmp/format/baked.glb")" = "$out" ] || fail "the pkg-config build reads differently"

echo "installed $(find "$prefix" -type f | wc -l) files ($headers headers); format, runtime (no Embree, no OpenSubdiv) and pkg-config consumers built and ran: $out; $frame"
