#!/usr/bin/env bash
# ./run demo: the default sample (samples/scenes/bunny-forest.json: the Stanford bunny of
# libcgal-demo on a ground plane under blender-data's forest.exr) end to end, then the player.
#
#   samples/demo.sh BUILD_DIR [--out DIR] [--size N] [--spp N] [--no-window]
#
# Steps (each timed; the table at the end gives the error, sizes and times):
#   1. assets     samples/assets.sh: meshes and maps from the Debian packages
#   2. sweep      trillium sweep over samples/demo-grid.json: one bake (the all-frequency preset,
#                 level 4 with 64 kept wavelet nodes per texel, on 128^2 atlases), the light
#                 archives (rotation table and prefiltered map), the paper's mode (the same
#                 visibility projected to level 1: 80 coefficients) and the all-frequency mode
#                 (sparse level 4, per-pixel lookup) rendered headless on the GL device and on
#                 the CPU, the Monte Carlo reference, the metrics, the baselines (SH PRT, IBL
#                 without shadows, Monte Carlo at equal time) and the trade-off plots
#   3. validate   trillium-validate on the object archive and both light archives, together
#   4. compare    trillium compare: an error picture per mode
# Then, with a display (and without --no-window), the player opens on the same archives.
# Everything goes to DIR (default <repo>/out/demo); a failing step stops the demo with its log.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:?usage: samples/demo.sh BUILD_DIR [--out DIR] [--size N] [--spp N] [--no-window]}"
shift
out="$root/out/demo" size=128 spp=512 window=1
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --size) size="$2"; shift 2 ;;
    --spp) spp="$2"; shift 2 ;;
    --no-window) window=0; shift ;;
    -h|--help) sed -n '2,20p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "demo: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
bin="$build/bin"
for tool in trillium trillium-validate trillium-player; do
  [ -x "$bin/$tool" ] || { echo "demo: $bin/$tool not found: build first (./run setup)" >&2; exit 1; }
done
mkdir -p "$out"
out="$(cd "$out" && pwd)"
rm -f "$out/timings.tsv"
scene="$root/assets/scenes/bunny-forest.json"

say() { printf '\033[1m[demo]\033[0m %s\n' "$*" >&2; }
# step NAME COMMAND...: runs it, keeps its output in DIR/logs/NAME.log, records its time.
step() {
  local name="$1"; shift
  mkdir -p "$out/logs"
  local log="$out/logs/$name.log" t0 t1
  say "$name: $*"
  t0=$(date +%s.%N)
  # stderr (progress lines) shows on the terminal and stays in the log.
  if ! "$@" > "$log" 2> >(tee "$log.err" >&2); then
    cat "$log.err" >&2
    echo "demo: step '$name' failed (log: $log, $log.err)" >&2
    exit 1
  fi
  t1=$(date +%s.%N)
  awk -v n="$name" -v a="$t0" -v b="$t1" 'BEGIN { printf "%s\t%.1f\n", n, b - a }' >> "$out/timings.tsv"
}

step assets "$root/samples/assets.sh" --trillium "$bin/trillium"
step sweep "$bin/trillium" sweep "$scene" --grid "$root/samples/demo-grid.json" -o "$out" \
  --size "${size}x${size}" --reference-spp "$spp" --gl-frames 2 --cpu-frames 2 --json
# The archives the sweep baked: the demo grid has one bake and two light archives (its cache
# names them by a hash of their flags, which do not depend on --size or --spp).
object=("$out"/cache/bake-*.glb)
lights=("$out"/cache/light-*.glb)
[ ${#object[@]} = 1 ] || { echo "demo: expected one bake in $out/cache, found ${#object[@]}" >&2; exit 1; }
step validate "$bin/trillium-validate" "${object[0]}" "${lights[@]}" --json
cp "$out/logs/validate.log" "$out/validate.json"
for m in paper all-frequency; do
  step "compare-$m" "$bin/trillium" compare "$out/renders/$m.exr" "$out/reference.exr" --json \
    -o "$out/error-$m.png"
done

python3 - "$out" <<'EOF'
import json, os, sys
out = sys.argv[1]
with open(os.path.join(out, "timings.tsv")) as f:
    seconds = dict(line.rstrip("\n").split("\t") for line in f if line.strip())
def load(name):
    with open(os.path.join(out, name)) as f:
        return json.load(f)
sweep, validate = load("results.json"), load("validate.json")
def num(v, f):
    return f.format(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else "-"
print()
print(f"Trillium demo: {os.path.basename(sweep['scene'])}, {sweep['width']}x{sweep['height']} pixels, "
      f"reference {sweep['reference_spp']} spp, GL device: {sweep['gl_device']}")
print(f"archives: {'valid' if validate.get('exitStatus', 1) == 0 else 'INVALID'} (trillium-validate)")
print()
print("| setting | relative MSE | PSNR linear (dB) | PSNR sRGB (dB) | SSIM | frame (ms) | clock | bake (s) | data (MB) |")
print("|---|---|---|---|---|---|---|---|---|")
for r in sweep["rows"]:
    mb = r["total_bytes"] / 1e6 if isinstance(r.get("total_bytes"), (int, float)) else None
    print(f"| {r['name']} | {num(r['relmse'], '{:.4g}')} | {num(r['psnr_linear_db'], '{:.2f}')} | "
          f"{num(r['psnr_srgb_db'], '{:.2f}')} | {num(r['ssim'], '{:.4f}')} | "
          f"{num(r['frame_ms'], '{:.3g}')} | {r.get('frame_clock') or '-'} | "
          f"{num(r['bake_s'], '{:.1f}')} | {num(mb, '{:.2f}')} |")
print()
print("Pictures:")
for m in ("paper", "all-frequency"):
    print(f"  PRT image ({m}): {out}/renders/{m}.exr (.png beside it)")
print(f"  reference:   {out}/reference.exr, {out}/reference.png")
for m in ("paper", "all-frequency"):
    print(f"  error ({m}): {out}/error-{m}.png")
print(f"  trade-off:   {out}/error-vs-frame-time.png, {out}/error-vs-size.png (and .svg), {out}/results.md")
print("Timings (s): " + ", ".join(f"{k} {v}" for k, v in seconds.items()))
EOF

if [ "$window" = 1 ] && [ -n "${DISPLAY:-}" ]; then
  say "opening the player (Esc quits; L switches light archives)"
  light_args=()
  for l in "${lights[@]}"; do light_args+=(--light "$l"); done
  "$bin/trillium-player" "${object[0]}" "${light_args[@]}" --scene "$scene" || true
fi
