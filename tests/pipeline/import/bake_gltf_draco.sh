#!/usr/bin/env bash
# `trillium bake` reads a Draco-compressed glTF (KHR_draco_mesh_compression) through the one tool
# that links the importer (TinyGLTF) and the container (Draco) together: the two Draco codecs are
# shared libraries with Draco hidden, so Debian's libdraco.so never takes over TinyGLTF's names.
# The input is an object archive (a valid glTF 2.0 binary with Draco geometry) baked from a
# generated scene; the re-bake must succeed and validate.
#   bake_gltf_draco.sh TRILLIUM TRILLIUM_VALIDATE
set -euo pipefail
trillium="$1" validate="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$trillium" generate furnace -o "$tmp/scene" -q
"$trillium" bake "$tmp/scene/scene.json" -o "$tmp/first.glb" --level 1 --dense 1 --atlas-res 128 -q
if ldd "$trillium" | grep -q 'libdraco\.so'; then
  echo "FAIL: $trillium links libdraco.so (its TinyGLTF copy would replace Debian's)" >&2
  exit 1
fi
"$trillium" bake "$tmp/first.glb" -o "$tmp/second.glb" --level 1 --dense 1 --atlas-res 128 -q
"$validate" "$tmp/second.glb" > "$tmp/report.txt" || { cat "$tmp/report.txt" >&2; exit 1; }
echo "baked a Draco glTF input: $(stat -c %s "$tmp/second.glb") bytes, valid"
