#!/usr/bin/env bash
# One call on a fresh machine with an NVIDIA GPU: build the runtime (Release), generate the
# analytic test archives at the all-frequency level, render every mode headless at 1920x1080 for
# N frames through EGL on the GPU, and print FPS and GPU milliseconds per mode (timer queries).
#
#   tests/gpu/run_gpu_bench.sh [--dry] [--frames N] [--size WxH] [--level L] [--k K]
#                              [--build DIR] [--out DIR] [--jobs N] [--install]
#
#   --dry      test the script itself without a GPU: Mesa llvmpipe, 160x90, level 3, 2 frames
#   --frames   timed frames per mode (default 50; the first frame, which compiles, is excluded)
#   --size     image size (default 1920x1080)
#   --level    basis level of the archives (default 5: the all-frequency target; paper mode
#              reads the level-1 projection of the same archives: the paper's 80 coefficients)
#   --k        wavelet nodes kept per texel (default 128)
#   --atlas    atlas resolution n of the archives (sphere 2n x n, ground n x n texels; default 32)
#   --build    build directory (default build-gpu); --out: where archives, JSON and images go
#   --install  install the Debian packages first (./run setup's list; needs root or sudo)
#
# Targets (issue 6, on an H100): >= 1000 FPS at 1080p for the paper's 80-coefficient mode,
# >= 60 FPS for the all-frequency mode at level 5. Exit status: 0 when every mode rendered (the
# targets are reported, not enforced), 1 on any failure, with a message saying what failed.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
dry=0 frames=50 size=1920x1080 level=5 k=128 atlas=32 build="$root/build-gpu" out="" jobs="$(nproc 2>/dev/null || echo 4)"
install=0
while [ $# -gt 0 ]; do
  case "$1" in
    --dry) dry=1 ;;
    --frames) frames="$2"; shift ;;
    --size) size="$2"; shift ;;
    --level) level="$2"; shift ;;
    --k) k="$2"; shift ;;
    --atlas) atlas="$2"; shift ;;
    --build) build="$2"; shift ;;
    --out) out="$2"; shift ;;
    --jobs) jobs="$2"; shift ;;
    --install) install=1 ;;
    -h|--help) sed -n '2,23p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "run_gpu_bench: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
if [ "$dry" = 1 ]; then
  # Small enough for llvmpipe; explicit flags given before --dry are kept only for frames.
  size=160x90 level=3 k=40 atlas=16
  [ "$frames" = 50 ] && frames=2
  export TRILLIUM_EGL_PLATFORM=surfaceless
fi
[ -n "$out" ] || out="$build/gpu-bench"
log() { printf '[gpu-bench] %s\n' "$*" >&2; }
die() { printf '[gpu-bench] error: %s\n' "$*" >&2; exit 1; }

# 1. The machine.
if [ "$dry" = 0 ]; then
  command -v nvidia-smi >/dev/null 2>&1 || die "nvidia-smi not found: no NVIDIA driver (use --dry to test the script on llvmpipe)"
  gpu="$(nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader 2>/dev/null | head -1)" \
    || die "nvidia-smi failed: the driver does not see a GPU"
  log "GPU: $gpu"
  # Headless EGL tries hardware devices first (runtime/gl/context.h); the reports below are
  # checked to have run on one (not on llvmpipe).
fi
for tool in cmake ninja c++ python3; do
  command -v "$tool" >/dev/null 2>&1 || { [ "$install" = 1 ] || die "'$tool' not found (rerun with --install, or install the packages of ./run)"; }
done

# 2. Build (Release): the player and the archive generator only.
if [ "$install" = 1 ]; then
  log "installing packages (./run setup builds the default tree too)"
  TRILLIUM_NO_FUZZ=1 "$root/run" setup >/dev/null || die "./run setup failed"
fi
log "configuring $build"
if ! cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DTRILLIUM_BUILD_PIPELINE=OFF \
    -DTRILLIUM_BUILD_BENCHMARKS=OFF -DTRILLIUM_BUILD_TESTS=ON >"$build.configure.log" 2>&1; then
  tail -20 "$build.configure.log" >&2
  die "cmake configure failed (log: $build.configure.log); missing packages? rerun with --install"
fi
log "building trillium-player and trillium-write-test-archives with $jobs jobs"
if ! cmake --build "$build" --parallel "$jobs" --target trillium_player trillium_write_test_archives \
    >"$build.build.log" 2>&1; then
  tail -30 "$build.build.log" >&2
  die "build failed (log: $build.build.log)"
fi
player="$build/bin/trillium-player"
writer="$build/bin/trillium-write-test-archives"

# 3. Archives: the analytic sphere on a ground plane, level $level, k nodes per texel, with a
#    hopf-icosa table at the same level and a prefiltered map.
mkdir -p "$out"
XX
log "archives written in $(( $(date +%s) - t0 )) s"

# 4. Every mode.
camera="1.5,1.15,2.1,0,0.35,0,50"
declare -a names=("paper-L1" "paper-L2" "wavelet-lookup" "wavelet-lookup-fragment" "wavelet-table")
declare -a flags=("--mode paper --paper-level 1" "--mode paper --paper-level 2" "--mode wavelet-lookup"
                  "--mode wavelet-lookup --shading fragment" "--mode wavelet-table")
status=0
for i in "${!names[@]}"; do
  name="${names[$i]}"
  log "rendering $name at $size, $frames frames"
  # shellcheck disable=SC2086
  if ! timeout 540 "$player" "$out/archives/object.glb" --light "$out/archives/light.glb" --headless --json \
      --size "$size" --camera "$camera" --frames $((frames + 1)) ${flags[$i]} \
      --out "$out/$name.png" >"$out/$name.json" 2>"$out/$name.log"; then
    tail -5 "$out/$name.log" >&2
    log "$name FAILED (log: $out/$name.log)"
    status=1
  fi
done

# 5. The table.
python3 - "$out" "$dry" "${names[@]}" <<'EOF'
import json, sys, os
out, dry, names = sys.argv[1], sys.argv[2] == "1", sys.argv[3:]
rows = []
for n in names:
    p = os.path.join(out, n + ".json")
    try:
        j = json.load(open(p))
    except Exception as e:
        rows.append((n, None, str(e)))
        continue
    rows.append((n, j, None))
dev = next((j["device"] for _, j, _ in rows if j), "?")
print(f"device: {dev}")
first = next((j for _, j, _ in rows if j), None)
if first:
    print(f"image {first['width']}x{first['height']}, level {first['level']}, {first['triangles']} triangles")
print(f"{'mode':<26} {'FPS':>9} {'GPU ms':>9} {'shade ms':>9} {'ids ms':>8} {'first frame ms':>15} {'upload ms':>10} {'GPU MiB':>8}")
for n, j, err in rows:
    if not j:
        print(f"{n:<26} failed: {err}")
        continue
    fr = j["frames"][1:] or j["frames"]
    shade = sorted(f["shade_ms"] for f in fr)[len(fr) // 2]
    ids = sorted(f["ids_ms"] for f in fr)[len(fr) // 2]
    gpu_total = next(p["gpu_bytes"] for p in j["memory"] if p["part"] == "total")
    print(f"{n:<26} {j['fps']:>9.1f} {j['gpu_ms_median']:>9.3f} {shade:>9.3f} {ids:>8.3f} "
          f"{j['first_frame_ms']:>15.1f} {j['upload_ms']:>10.1f} {gpu_total / 2**20:>8.1f}")
print("targets (H100): paper-L1 >= 1000 FPS at 1080p; wavelet-lookup >= 60 FPS at level 5")
if not dry and any(j and j.get("software_renderer") for _, j, _ in rows):
    print("error: the frames ran on a software renderer, not the GPU (EGL found no NVIDIA device;"
          " check the driver's EGL vendor file, e.g. /usr/share/glvnd/egl_vendor.d/10_nvidia.json)")
    sys.exit(1)
EOF
[ "$status" = 0 ] || die "some modes failed (see above)"
log "JSON reports and images in $out"
