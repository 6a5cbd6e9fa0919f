#!/bin/sh
# The cross-architecture replay test (issue 15, docs/replay.md "Across architectures"): the same replay
# on x86-64 (the host preset's plv_replay) and on aarch64 (this build's plv_replay under qemu-aarch64)
# must give the same trajectory to a stated tolerance, on
#   (a) a short sequence rendered by the host's plv_render into this test's own temporary folder, and
#   (b) the first frames of the shared EuRoC MH_05 clip (skipped with a message when ../shared is absent).
# Prints, per case, whether trajectory.tum is bit-identical, the first pose that differs, and the largest
# position and rotation differences; fails above the tolerance or when the poses' stamps differ.
# Exit 77 (ctest SKIP_RETURN_CODE) when the host binaries are absent.
#
# usage: cross_arch_replay.sh HOST_BUILD_DIR EUROC_DIR POS_TOL_M ROT_TOL_DEG RENDER_SECONDS EUROC_FRAMES \
#          -- TARGET_PLV_REPLAY_COMMAND...
# (the target command is the emulator and its options followed by the aarch64 plv_replay).
set -eu

if [ "$#" -lt 8 ] || [ "$7" != "--" ]; then
  echo "usage: $0 HOST_BUILD_DIR EUROC_DIR POS_TOL_M ROT_TOL_DEG RENDER_SECONDS EUROC_FRAMES -- TARGET_PLV_REPLAY..." >&2
  exit 2
fi
host_dir=$1 euroc_dir=$2 pos_tol=$3 rot_tol=$4 seconds=$5 frames=$6
shift 7

host_replay=$host_dir/apps/plv_replay
host_render=$host_dir/apps/plv_render
for exe in "$host_replay" "$host_render"; do
  if [ ! -x "$exe" ]; then
    echo "SKIP: no host $(basename "$exe") at $exe (build the host preset first:" \
         "cmake --build build/host --target plv_replay plv_render; or set PLV_HOST_BUILD_DIR)"
    exit 77
  fi
done

tmp=$(mktemp -d "${TMPDIR:-/tmp}/plv_cross_arch.XXXXXX")
trap 'rm -rf "$tmp"' EXIT INT TERM

# compare NAME HOST_TUM TARGET_TUM: prints the differences, returns 1 above the tolerance.
compare() {
  if cmp -s "$2" "$3"; then
    echo "$1: trajectory.tum bit-identical ($(grep -vc '^#' "$2") poses)"
    return 0
  fi
  awk -v name="$1" -v pos_tol="$pos_tol" -v rot_tol="$rot_tol" '
    FNR == NR { if ($1 !~ /^#/) { n++; t[n] = $1; for (i = 2; i <= 8; i++) a[n, i] = $i }; next }
    $1 !~ /^#/ {
      m++
      if (m > n || $1 != t[m]) { printf "%s: pose %d: stamp %s on aarch64, %s on x86-64\n", name, m, $1, t[m]; bad = 1; exit }
      dp = sqrt(($2 - a[m, 2]) ^ 2 + ($3 - a[m, 3]) ^ 2 + ($4 - a[m, 4]) ^ 2)
      # Angle of q_x86^-1 q_arm [deg], from the normalized quaternions as 4 atan2(|qa - s qb|, |qa + s qb|)
      # (s: the sign of their dot product): exact near 0, unlike acos of the dot product.
      na = sqrt(a[m, 5] ^ 2 + a[m, 6] ^ 2 + a[m, 7] ^ 2 + a[m, 8] ^ 2)
      nb = sqrt($5 ^ 2 + $6 ^ 2 + $7 ^ 2 + $8 ^ 2)
      s = ($5 * a[m, 5] + $6 * a[m, 6] + $7 * a[m, 7] + $8 * a[m, 8]) < 0 ? -1 : 1
      dm = 0; ds = 0
      for (i = 5; i <= 8; i++) { dm += (a[m, i] / na - s * $i / nb) ^ 2; ds += (a[m, i] / na + s * $i / nb) ^ 2 }
      dr = 4 * atan2(sqrt(dm), sqrt(ds)) * 45 / atan2(1, 1)
      differ = 0
      for (i = 2; i <= 8; i++) if ($i != a[m, i]) differ = 1
      if (differ && first == 0) first = m
      if (dp > max_dp) { max_dp = dp; at_dp = m }
      if (dr > max_dr) { max_dr = dr; at_dr = m }
    }
    END {
      if (bad) exit 1
      if (m != n) { printf "%s: %d poses on aarch64, %d on x86-64\n", name, m, n; exit 1 }
      printf "%s: %d poses, first difference at pose %d; max position difference %.3g m (pose %d), " \
             "max rotation difference %.3g deg (pose %d); tolerance %s m, %s deg\n",
             name, n, first, max_dp, at_dp, max_dr, at_dr, pos_tol, rot_tol
      if (max_dp > pos_tol || max_dr > rot_tol) { printf "%s: FAIL: above the tolerance\n", name; exit 1 }
    }' "$2" "$3"
}

status=0
# run_case NAME DATASET "OPTIONS" TARGET_COMMAND...: the replay on both architectures, then compare.
# OPTIONS is split into words (plain options without spaces).
run_case() {
  name=$1 dataset=$2 opts=$3
  shift 3
  # shellcheck disable=SC2086
  if ! "$host_replay" --dataset "$dataset" --out "$tmp/$name.x86_64" $opts > "$tmp/$name.x86_64.log" 2>&1; then
    cat "$tmp/$name.x86_64.log"
    echo "$name: FAIL: host plv_replay failed"
    status=1
    return 0
  fi
  t0=$(date +%s)
  # shellcheck disable=SC2086
  if ! "$@" --dataset "$dataset" --out "$tmp/$name.aarch64" $opts > "$tmp/$name.aarch64.log" 2>&1; then
    cat "$tmp/$name.aarch64.log"
    echo "$name: FAIL: aarch64 plv_replay failed"
    status=1
    return 0
  fi
  echo "$name: plv_replay $opts; aarch64 run $(($(date +%s) - t0)) s under the emulator"
  compare "$name" "$tmp/$name.x86_64/trajectory.tum" "$tmp/$name.aarch64/trajectory.tum" || status=1
}

# (a) Rendered: at rest 1 s (static initialization), then the smooth start into motion.
if ! "$host_render" --out "$tmp/render" --seconds "$seconds" --seed 1 > "$tmp/render.log" 2>&1; then
  cat "$tmp/render.log"
  echo "rendered: FAIL: host plv_render failed"
  exit 1
fi
run_case rendered "$tmp/render/mav0" "--init static" "$@"

# (b) EuRoC MH_05 from the ground-truth state (the front end and the filter from the first frame).
mh05=$euroc_dir/MH_05_difficult_clip/mav0
if [ -d "$mh05" ]; then
  run_case euroc_mh05 "$mh05" "--init gt --max-frames $frames" "$@"
else
  echo "euroc_mh05: skipped: no EuRoC clip at $mh05 (../shared/data/euroc absent)"
fi
exit "$status"
