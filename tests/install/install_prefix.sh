# Sourced by the install tests (with `build` set): a temporary folder $tmp removed at exit,
# fail MESSAGE, and Trillium installed from $build into $prefix ($tmp/prefix).
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
prefix="$tmp/prefix"
cmake --install "$build" --prefix "$prefix" > "$tmp/install.log" 2>&1 ||
  { cat "$tmp/install.log" >&2; fail "cmake --install"; }
