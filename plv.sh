#!/usr/bin/env bash
# PLV's one entry script.
#   ./plv.sh setup   install the Debian packages PLV needs (idempotent)
#   ./plv.sh demo    setup, build (host preset) and run the main job on the bundled default
#   ./plv.sh test    setup, then build and run the whole test suite: host, host-debug (ASan+UBSan),
#                    host-tsan (ThreadSanitizer, the multi-threaded code), aarch64 (under qemu)
set -euo pipefail
cd "$(dirname "$0")"

PKGS=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev
  libopencv-dev libopencv-contrib-dev
  libgtest-dev googletest libbenchmark-dev
  g++-aarch64-linux-gnu qemu-user
  clang-format clang-tidy
  qemu-system-x86 qemu-system-arm busybox-static kmod cpio
)

setup() {
  local missing=()
  for p in "${PKGS[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ "${#missing[@]}" -eq 0 ]; then
    echo "setup: all ${#PKGS[@]} packages already installed"
    return 0
  fi
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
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
    setup
    build host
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
  *)
    sed -n '2,7p' "$0"
    exit 2
    ;;
esac
