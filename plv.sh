#!/usr/bin/env bash
# PLV's one entry script.
#   ./plv.sh setup   install the Debian packages PLV needs (idempotent)
#   ./plv.sh demo    setup, build (host preset), render the bundled default sequence (once) and replay it
#   ./plv.sh sim     setup, build and run the paper's simulation study (plv_sim; options pass through)
#   ./plv.sh test    setup, then build and run the whole test suite: host, host-debug (ASan+UBSan),
#                    host-tsan (ThreadSanitizer, the multi-threaded code), aarch64 (under qemu)
#   ./plv.sh bundle  setup, build the aarch64 preset's programs and pack the board's tarball
#                    (plv-<version>-Linux-aarch64.tar.gz, docs/deploy.md); prints its path
set -euo pipefail
cd "$(dirname "$0")"

PKGS=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libopencv-dev libopencv-contrib-dev zlib1g-dev libpng-dev
  libgtest-dev googletest libbenchmark-dev
  g++-aarch64-linux-gnu qemu-user
  clang-format clang-tidy clang-14 libclang-rt-14-dev lld
  qemu-system-x86 qemu-system-arm busybox-static kmod cpio
)

# The aarch64 preset's OpenCV subset, from Debian multiarch (see ../shared/notes/platform-facts.md):
# core, imgproc (LSD), video (KLT), the features2d/calib3d runtimes, libpng (the EuRoC replay's PNG
# decoder; it upgrades the amd64 libpng to the same version), zlib (the PNG decoder's test) and
# GoogleTest. The full libopencv-dev:arm64 would replace the amd64 OpenCV, so only these, without
# recommends. No contrib and no imgcodecs on arm64. yaml-cpp: only the runtime libyaml-cpp0.7:arm64
# (libyaml-cpp-dev:arm64 cannot be co-installed with the amd64 one; the headers are shared, see
# cmake/yaml_cpp.cmake).
ARM64_PKGS=(
  libopencv-core-dev:arm64 libopencv-imgproc-dev:arm64 libopencv-video-dev:arm64
  libopencv-features2d406:arm64 libopencv-calib3d406:arm64 libpng-dev:arm64 zlib1g-dev:arm64 libgtest-dev:arm64
  libyaml-cpp0.7:arm64
)

setup() {
  local missing=() sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  # arm64 as a foreign architecture (idempotent: skipped when already there).
  if ! dpkg --print-foreign-architectures | grep -qx arm64; then
    echo "setup: dpkg --add-architecture arm64"
    $sudo dpkg --add-architecture arm64
  fi
  for p in "${PKGS[@]}" "${ARM64_PKGS[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ "${#missing[@]}" -eq 0 ]; then
    echo "setup: all $((${#PKGS[@]} + ${#ARM64_PKGS[@]})) packages already installed"
    return 0
  fi
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  # --no-remove: abort rather than let a conflict take the amd64 OpenCV away.
  $sudo apt-get install -y -qq --no-install-recommends --no-remove "${missing[@]}"
  # The arm64 subset must not have displaced the host's OpenCV (contrib included).
  for p in libopencv-dev libopencv-contrib-dev; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" ||
      { echo "setup: $p is no longer installed" >&2; return 1; }
  done
}

jobs() { nproc 2>/dev/null || echo 2; }

build() {  # build PRESET
  cmake --preset "$1" >/dev/null
  cmake --build --preset "$1" -j "$(jobs)"
}

cmd="${1:-}"
shift || true
case "$cmd" in
  setup) setup ;;
  demo)
    # The bundled default: a rendered 30 s sequence (plv_render, seed 1; rendered once, then reused),
    # replayed through drivers -> front end -> PLV-IEKF with automatic initialization (static at rest,
    # dynamic while moving: docs/init.md); prints the summary.
    # Extra arguments go to plv_replay (e.g. --variant iekf, --realtime).
    setup
    cmake --preset host >/dev/null
    cmake --build --preset host -j "$(jobs)" --target plv_render plv_replay
    seq_dir=out/render/default
    if [ ! -f "$seq_dir/.complete" ]; then
      rm -rf "$seq_dir"
      ./build/host/apps/plv_render --out "$seq_dir" --seconds 30 --seed 1
      touch "$seq_dir/.complete"
    else
      echo "demo: reusing $seq_dir (rendered before; delete it to render again)"
    fi
    ./build/host/apps/plv_replay --dataset "$seq_dir" --variant plv-iekf --init auto --out out/replay/default "$@"
    ;;
  sim)
    # The paper's simulation study (measurement-level Monte Carlo), options passed to plv_sim.
    setup
    cmake --preset host >/dev/null
    cmake --build --preset host -j "$(jobs)" --target plv_sim
    ./build/host/apps/plv_sim "$@"
    ;;
  test)
    # Every preset runs even if an earlier one failed; the exit status says whether all passed.
    setup
    failed=()
    times=()
    for preset in host host-debug host-tsan aarch64; do
      echo "=== $preset: build"
      t0=$(date +%s)
      if build "$preset"; then
        t1=$(date +%s)
        echo "=== $preset: test (build took $((t1 - t0)) s)"
        ctest --preset "$preset" || failed+=("$preset (tests)")
        times+=("$(printf '%-10s build %4d s  test %4d s' "$preset" $((t1 - t0)) $(($(date +%s) - t1)))")
      else
        failed+=("$preset (build)")
        times+=("$(printf '%-10s build FAILED after %d s' "$preset" $(($(date +%s) - t0)))")
      fi
    done
    printf '=== %s\n' "${times[@]}"
    if [ "${#failed[@]}" -gt 0 ]; then
      echo "=== FAILED: ${failed[*]}"
      exit 1
    fi
    echo "=== all presets passed"
    ;;
  bundle)
    # The deploy bundle: only the programs it installs (target plv_bundle), not the tests; then CPack.
    setup
    cmake --preset aarch64 >/dev/null
    cmake --build build/aarch64 -j "$(jobs)" --target plv_bundle
    log="$(cd build/aarch64 && cpack --config CPackConfig.cmake)" || { echo "$log"; exit 1; }
    tarball="$(sed -n 's/^CPack: - package: \(.*\) generated\.$/\1/p' <<<"$log")"
    [ -f "$tarball" ] || { echo "$log"; echo "bundle: cpack made no tarball" >&2; exit 1; }
    echo "bundle: $tarball"
    ;;
  *)
    sed -n '2,10p' "$0"
    exit 2
    ;;
esac
