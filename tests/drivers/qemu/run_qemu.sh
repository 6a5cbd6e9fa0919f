#!/usr/bin/env bash
# Runs driver tests inside a QEMU guest on Debian's real kernel, with the virtual
# devices the tests need: vcan (SocketCAN), vivid (V4L2) and, on x86_64, parport_pc + spi-lm70llp
# (an SPI master on the emulated parallel port) with spidev bound to spi0.0.
#
#   run_qemu.sh ARCH WORKDIR TEST... [--libdir DIR]... [--support FILE...]
#
# Each TEST (a binary or a busybox sh script) is run in the guest; it passes with exit status 0.
# Support files (programs the tests call) are copied to /opt in the guest.
# Dynamically linked binaries (tests or support files): their program interpreter (the loader) and
# the shared libraries they need (readelf -d NEEDED, recursively) are looked up in the --libdir
# folders, in order, and copied to the guest's /lib (LD_LIBRARY_PATH=/lib there). A needed library
# found in none of them fails the run (naming it), it is never left out.
#
# ARCH is x86_64 or aarch64 (QEMU virt board, cortex-a72; no SPI master there, so only vcan and vivid).
# WORKDIR caches the kernel .deb, its unpacked tree and the initramfs. Exit status: 0 all guest tests
# passed, 1 a guest test failed (or the guest did not finish), 77 skipped (a tool or the kernel package
# is unavailable, e.g. offline or no arm64 apt architecture) -- ctest treats 77 as "skipped"
# (SKIP_RETURN_CODE).
set -uo pipefail

skip() { echo "SKIP: $*"; exit 77; }
die() { echo "FAIL: $*"; exit 1; }

[ $# -ge 3 ] || { echo "usage: $0 ARCH WORKDIR TEST_BINARY..."; exit 2; }
arch=$1; work=$2; shift 2
tests=()
support=()
libdirs=()
dest=tests
while [ $# -gt 0 ]; do
  case "$1" in
    --support) dest=support ;;
    --libdir)
      [ $# -ge 2 ] || { echo "usage: --libdir needs a folder"; exit 2; }
      [ -d "$2" ] || { echo "FAIL: --libdir $2 is not a folder"; exit 1; }
      libdirs+=("$(realpath "$2")")
      shift ;;
    *) if [ "$dest" = tests ]; then tests+=("$(realpath "$1")"); else support+=("$(realpath "$1")"); fi ;;
  esac
  shift
done
case "$arch" in
  x86_64)
    qemu=qemu-system-x86_64; qemu_pkg=qemu-system-x86; flavour=amd64; apt_arch=""
    mods=(vcan can-raw vivid parport_pc spi-lm70llp)
    qemu_args=(-accel tcg,thread=multi -cpu max -smp 2 -m 512M
               -chardev file,id=pp,path=parport.out -parallel chardev:pp)
    console=ttyS0 ;;
  aarch64)
    qemu=qemu-system-aarch64; qemu_pkg=qemu-system-arm; flavour=arm64; apt_arch=":arm64"
    mods=(vcan can-raw vivid)
    qemu_args=(-M virt -cpu cortex-a72 -accel tcg,thread=multi -smp 2 -m 512M)
    console=ttyAMA0 ;;
  *) skip "arch $arch is not supported by this harness" ;;
esac

for tool in "$qemu" depmod modprobe cpio gzip dpkg-deb apt-cache apt-get readelf; do
  command -v "$tool" >/dev/null 2>&1 || PATH="$PATH:/sbin:/usr/sbin" command -v "$tool" >/dev/null 2>&1 ||
    skip "$tool not found (./plv.sh setup installs $qemu_pkg busybox-static kmod cpio)"
done
export PATH="$PATH:/sbin:/usr/sbin"

mkdir -p "$work" || die "cannot create $work"
cd "$work" || die "cannot enter $work"

fetch() {  # fetch PATTERN PACKAGE: a .deb matching PATTERN in WORKDIR, else apt-get download PACKAGE
  local f
  f=$(ls $1 2>/dev/null | head -n 1)
  if [ -z "$f" ]; then
    echo "fetching $2 with apt-get download" >&2
    apt-get download "$2" >download.log 2>&1 || return 1
    f=$(ls $1 2>/dev/null | head -n 1)
  fi
  [ -n "$f" ] && echo "$f"
}

find_lib() {  # find_lib NAME: the first --libdir folder's NAME
  local d
  for d in "${libdirs[@]}"; do
    [ -e "$d/$1" ] && { echo "$d/$1"; return 0; }
  done
  return 1
}

copy_deps() {  # copy_deps ELF: ELF's loader and NEEDED libraries (recursively) into initrd/lib
  local elf=$1 interp lib found
  readelf -h "$elf" >/dev/null 2>&1 || return 0  # a script: nothing to resolve
  interp=$(readelf -l "$elf" | sed -n 's/.*Requesting program interpreter: \(.*\)]$/\1/p')
  if [ -n "$interp" ] && [ ! -e "initrd$interp" ]; then
    found=$(find_lib "$(basename "$interp")") ||
      die "loader $interp of $(basename "$elf") not found in --libdir folders: ${libdirs[*]:-none given}"
    mkdir -p "initrd$(dirname "$interp")" || die "cannot create initrd$(dirname "$interp")"
    cp -L "$found" "initrd$interp" || die "cannot copy $found"
  fi
  for lib in $(readelf -d "$elf" | sed -n 's/.*(NEEDED).*\[\(.*\)\]$/\1/p'); do
    [ -e "initrd/lib/$lib" ] && continue
    found=$(find_lib "$lib") ||
      die "$lib (needed by $(basename "$elf")) not found in --libdir folders: ${libdirs[*]:-none given}"
    cp -L "$found" "initrd/lib/$lib" || die "cannot copy $found"
    copy_deps "$found"
  done
}

# Static busybox for the guest: the host's for x86_64, the arm64 package's for aarch64.
if [ "$arch" = x86_64 ]; then
  busybox_bin=$(command -v busybox) || skip "busybox not found (install busybox-static)"
  file -L "$busybox_bin" 2>/dev/null | grep -q "statically linked" ||
    ldd "$busybox_bin" 2>&1 | grep -q "not a dynamic" || skip "busybox is not statically linked (install busybox-static)"
else
  bdeb=$(fetch 'busybox-static_*_arm64.deb' "busybox-static:arm64") ||
    skip "cannot download busybox-static:arm64 (dpkg --add-architecture arm64 && apt-get update?): $(tail -n 1 download.log)"
  rm -rf bbroot && dpkg-deb -x "$bdeb" bbroot || die "dpkg-deb -x $bdeb failed"
  busybox_bin=$PWD/bbroot/bin/busybox
fi

# The kernel: the version linux-image-$flavour depends on, fetched as a .deb (never installed).
deb=$(ls linux-image-*-${flavour}_*.deb 2>/dev/null | head -n 1)
if [ -z "$deb" ]; then
  pkg=$(apt-cache depends "linux-image-${flavour}${apt_arch}" 2>/dev/null | grep -o "linux-image-[0-9][^ :]*-${flavour}" | head -n 1)
  [ -n "$pkg" ] || skip "apt-cache does not know linux-image-${flavour}${apt_arch} (apt-get update; arm64: dpkg --add-architecture arm64)"
  deb=$(fetch "linux-image-*-${flavour}_*.deb" "${pkg}${apt_arch}") ||
    skip "cannot download ${pkg}${apt_arch} (offline?): $(tail -n 1 download.log)"
fi
if [ ! -f kroot/.unpacked ] || [ "$(cat kroot/.unpacked)" != "$deb" ]; then
  rm -rf kroot
  dpkg-deb -x "$deb" kroot || die "dpkg-deb -x $deb failed"
  echo "$deb" >kroot/.unpacked
fi
kver=$(ls kroot/lib/modules | head -n 1)
vmlinuz=kroot/boot/vmlinuz-$kver
[ -f "$vmlinuz" ] || die "no $vmlinuz in $deb"
[ -f kroot/lib/modules/$kver/modules.dep ] || depmod -b kroot "$kver" || die "depmod failed"

# Modules and their dependencies, in load order.
modprobe -a -d kroot -S "$kver" --show-depends "${mods[@]}" >modules.order 2>modprobe.err ||
  die "modprobe --show-depends: $(cat modprobe.err)"

rm -rf initrd && mkdir -p initrd/bin initrd/lib initrd/tests initrd/opt initrd/proc initrd/sys initrd/dev initrd/tmp initrd/mods
cp "$busybox_bin" initrd/bin/busybox
: >initrd/modules.list
while read -r cmd path args; do
  [ "$cmd" = insmod ] || continue
  base=$(basename "$path")
  grep -qx "/mods/$base" initrd/modules.list && continue
  cp "$path" "initrd/mods/$base"
  echo "/mods/$base" >>initrd/modules.list
done <modules.order
for t in "${tests[@]}"; do
  [ -x "$t" ] || die "test $t missing"
  cp "$t" initrd/tests/
done
for f in "${support[@]}"; do
  [ -e "$f" ] || die "support file $f missing"
  cp "$f" initrd/opt/
done
for f in "${tests[@]}" "${support[@]}"; do copy_deps "$f"; done
cat >initrd/init <<'INIT'
#!/bin/busybox sh
/bin/busybox --install -s /bin
export LD_LIBRARY_PATH=/lib
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
for m in $(cat /modules.list); do
  case "$m" in
    */vivid.ko) insmod "$m" n_devs=1 node_types=0x1 || echo "PLV-SETUP insmod $m failed" ;;
    *) insmod "$m" || echo "PLV-SETUP insmod $m failed" ;;
  esac
done
ip link add dev vcan0 type vcan && ip link set vcan0 mtu 72 && ip link set up vcan0 || echo "PLV-SETUP vcan0 failed"
ip link add dev vcan1 type vcan && ip link set vcan1 mtu 16 && ip link set up vcan1 || echo "PLV-SETUP vcan1 failed"
if [ -e /sys/bus/spi/devices/spi0.0 ]; then
  echo spidev >/sys/bus/spi/devices/spi0.0/driver_override
  echo spi0.0 >/sys/bus/spi/drivers/spidev/bind || echo "PLV-SETUP spidev bind failed"
fi
fails=0
for t in /tests/*; do
  "$t" --gtest_color=no
  rc=$?
  echo "PLV-TEST $(basename "$t") rc=$rc"
  [ $rc -eq 0 ] || fails=$((fails + 1))
done
echo "PLV-QEMU-DONE fails=$fails uptime=$(cut -d' ' -f1 /proc/uptime)"
poweroff -f
INIT
chmod +x initrd/init
(cd initrd && find . | cpio -o -H newc --quiet | gzip -1) >initrd.img || die "cpio failed"

echo "booting $kver under $qemu (TCG)"
start=$(date +%s)
timeout 150 "$qemu" "${qemu_args[@]}" -nographic -no-reboot -kernel "$vmlinuz" -initrd initrd.img -net none \
  -append "console=$console quiet loglevel=4 panic=-1 rdinit=/init" >guest.log 2>&1
qrc=$?
cat guest.log
echo "qemu exit $qrc after $(( $(date +%s) - start )) s"
grep -q "PLV-SETUP" guest.log && echo "WARNING: guest setup problems (see PLV-SETUP lines)"
grep -q "PLV-QEMU-DONE fails=0" guest.log && exit 0
grep -q "PLV-QEMU-DONE" guest.log && die "guest tests failed"
die "the guest did not finish (qemu exit $qrc)"
