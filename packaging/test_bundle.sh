#!/usr/bin/env bash
# ctest bundle_packages (label bundle, aarch64 preset; docs/deploy.md): installs the build into a fresh
# temporary prefix, derives the runtime packages from every installed program's NEEDED entries
# (needed_packages.sh, recursively) and fails, printing the diff, when README.bundle.md's list differs in
# either direction. Then checks the installed tree (programs, configuration, unit) and the systemd unit
# with systemd-analyze verify (skipped, with a message, where systemd-analyze is missing), and runs the
# installed plv_live with the installed configuration (under EMULATOR, e.g. qemu-aarch64 and its
# arguments, space-separated; "" runs it natively): it must be the estimator build, load the
# configuration and both calibration files, and stop at the (missing) camera.
#
#   packaging/test_bundle.sh CMAKE BUILD_DIR README EMULATOR LIBDIR...
set -euo pipefail
[ "$#" -ge 5 ] || { echo "usage: $0 CMAKE BUILD_DIR README EMULATOR LIBDIR..." >&2; exit 2; }
cmake="$1" build="$2" readme="$3"
read -r -a emulator <<<"$4"
shift 4
here="$(cd "$(dirname "$0")" && pwd)"
libdir_args=()
for d in "$@"; do libdir_args+=(--libdir "$d"); done

tmp="$(mktemp -d "${TMPDIR:-/tmp}/plv_bundle_test.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
prefix="$tmp/plv"
"$cmake" --install "$build" --prefix "$prefix" >"$tmp/install.log" ||
  { cat "$tmp/install.log"; echo "FAIL: cmake --install $build" >&2; exit 1; }

failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

# The installed tree: at least plv_live, the sender and the platform check; the config and what it names.
for f in bin/plv_live bin/plv_can_imu_sender bin/platform_check README.md share/plv/systemd/plv-live.service \
         share/plv/config/plv_live.yaml; do
  [ -e "$prefix/$f" ] || fail "the bundle has no $f"
done
while read -r cal; do
  [ -f "$prefix/$cal" ] || fail "share/plv/config/plv_live.yaml names $cal, which the bundle does not have"
done < <(sed -n 's/^ *calibration: *\([^ #]*\).*/\1/p' "$prefix/share/plv/config/plv_live.yaml")
echo "installed programs: $(cd "$prefix/bin" && echo *)"

# The installed plv_live with the installed configuration, from the prefix (as the unit runs it), the camera
# replaced by a path that does not exist: the calibration is loaded before any device is opened.
sed "s#/dev/video0#$tmp/no_camera#" "$prefix/share/plv/config/plv_live.yaml" >"$tmp/plv_live.yaml"
rc=0
(cd "$prefix" && "${emulator[@]}" bin/plv_live "$tmp/plv_live.yaml" --duration 1 --out "$tmp/out") \
  >"$tmp/live.out" 2>"$tmp/live.err" || rc=$?
if [ "$rc" -eq 1 ] && grep -q "$tmp/no_camera" "$tmp/live.err" && ! grep -q "without the estimator" "$tmp/live.err"; then
  echo "plv_live: estimator build, configuration and calibration loaded, stopped at the camera: $(head -n 1 "$tmp/live.err")"
else
  cat "$tmp/live.out" "$tmp/live.err" >&2
  fail "the installed plv_live with share/plv/config/plv_live.yaml: exit status $rc, expected 1 at the missing camera"
fi

# The package list: derived from the installed programs against the README's block.
programs=("$prefix"/bin/*)
if ! bash "$here/needed_packages.sh" --block "${libdir_args[@]}" "${programs[@]}" >"$tmp/derived.md"; then
  fail "needed_packages.sh could not derive the package list"
else
  sed -n '/^<!-- needed-packages:/,/^<!-- end needed-packages -->/p' "$readme" >"$tmp/readme.md"
  [ -s "$tmp/readme.md" ] || fail "$readme has no needed-packages block"
  if diff -u --label "README ($readme)" --label "derived from the installed programs' NEEDED" \
      "$tmp/readme.md" "$tmp/derived.md"; then
    echo "package list: the README's $(grep -c '^  ' "$tmp/derived.md") packages match the programs' NEEDED entries"
  else
    fail "the README's package list differs from the derived one (above). Regenerate the block:" \
      "cmake --install $build --prefix DIR && packaging/needed_packages.sh --block DIR/bin/*"
  fi
fi

# The systemd unit, with the install prefix in place of /opt/plv (verify checks that ExecStart exists).
if command -v systemd-analyze >/dev/null 2>&1; then
  sed "s#/opt/plv#$prefix#g" "$prefix/share/plv/systemd/plv-live.service" >"$tmp/plv-live.service"
  if systemd-analyze verify "$tmp/plv-live.service" >"$tmp/verify.log" 2>&1 && ! [ -s "$tmp/verify.log" ]; then
    echo "systemd unit: systemd-analyze verify clean"
  else
    cat "$tmp/verify.log" >&2
    fail "systemd-analyze verify plv-live.service"
  fi
else
  echo "systemd unit: systemd-analyze not found, verify skipped"
fi

if [ "$failures" -gt 0 ]; then
  echo "bundle_packages: $failures check(s) failed" >&2
  exit 1
fi
echo "bundle_packages: all checks passed"
