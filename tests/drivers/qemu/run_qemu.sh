#!/usr/bin/env bash
# Runs statically linked driver tests inside a QEMU guest on Debian's real kernel, with the virtual
# devices the tests need: vcan (SocketCAN), vivid (V4L2) and, on x86_64, parport_pc + spi-lm70llp
# (an SPI master on the emulated parallel port) with spidev bound to spi0.0.
#
#   run_qemu.sh ARCH WORKDIR TEST_BINARY...
#
# ARCH is x86_64 (aarch64 is not wired up yet). WORKDIR caches the kernel .deb, its unpacked tree and
# the initramfs. Exit status: 0 all guest tests passed, 1 a guest test failed (or the guest did not
# finish), 77 skipped (a tool or the kernel package is unavailable, e.g. offline) -- ctest treats 77
# as "skipped" (SKIP_RETURN_CODE).
set -uo pipefail

skip() { echo "SKIP: $*"; exit 77; }
die() { echo "FAIL: $*"; exit 1; }

[ $# -ge 3 ] || { echo "usage: $0 ARCH WORKDIR TEST_BINARY..."; exit 2; }
arch=$1; work=$2; shift 2
tests=()
for t in "$@"; do tests+=("$(realpath "$t")"); done
[ "$arch" = x86_64 ] || skip "arch $arch is not supported by this harness yet"

for tool in qemu-system-x86_64 busybox depmod modprobe cpio gzip dpkg-deb apt-cache; do
  command -v "$tool" >/dev/null 2>&1 || PATH="$PATH:/sbin:/usr/sbin" command -v "$tool" >/dev/null 2>&1 ||
    skip "$tool not found (./plv.sh setup installs qemu-system-x86 busybox-static kmod cpio)"
done
export PATH="$PATH:/sbin:/usr/sbin"
busybox_bin=$(command -v busybox)
file -L "$busybox_bin" 2>/dev/null | grep -q "statically linked" ||
  ldd "$busybox_bin" 2>&1 | grep -q "not a dynamic" || skip "busybox is not statically linked (install busybox-static)"

mkdir -p "$work" || die "cannot create $work"
cd "$work" || die "cannot enter $work"

# The kernel: the version linux-image-amd64 depends on, fetched as a .deb (never installed).
deb=$(ls linux-image-*-amd64_*.deb 2>/dev/null | head -n 1)
if [ -z "$deb" ]; then
  pkg=$(apt-cache depends linux-image-amd64 2>/dev/null | grep -o 'linux-image-[0-9][^ ]*-amd64' | head -n 1)
  [ -n "$pkg" ] || skip "apt-cache does not know linux-image-amd64 (run apt-get update)"
  echo "fetching $pkg with apt-get download"
  apt-get download "$pkg" >download.log 2>&1 || skip "cannot download $pkg (offline?): $(tail -n 1 download.log)"
  deb=$(ls linux-image-*-amd64_*.deb 2>/dev/null | head -n 1)
  [ -n "$deb" ] || skip "apt-get download produced no .deb"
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
mods=(vcan can-raw vivid parport_pc spi-lm70llp)
modprobe -a -d kroot -S "$kver" --show-depends "${mods[@]}" >modules.order 2>modprobe.err ||
  die "modprobe --show-depends: $(cat modprobe.err)"

rm -rf initrd && mkdir -p initrd/bin initrd/tests initrd/proc initrd/sys initrd/dev initrd/tmp initrd/mods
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
  [ -x "$t" ] || die "test binary $t missing"
  cp "$t" initrd/tests/
done
cat >initrd/init <<'INIT'
#!/bin/busybox sh
/bin/busybox --install -s /bin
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

echo "booting $kver under qemu-system-x86_64 (TCG)"
start=$(date +%s)
timeout 150 qemu-system-x86_64 -accel tcg,thread=multi -cpu max -smp 2 -m 512M -nographic -no-reboot \
  -kernel "$vmlinuz" -initrd initrd.img -net none \
  -chardev file,id=pp,path=parport.out -parallel chardev:pp \
  -append "console=ttyS0 quiet loglevel=4 panic=-1 rdinit=/init" >guest.log 2>&1
qrc=$?
cat guest.log
echo "qemu exit $qrc after $(( $(date +%s) - start )) s"
grep -q "PLV-SETUP" guest.log && echo "WARNING: guest setup problems (see PLV-SETUP lines)"
grep -q "PLV-QEMU-DONE fails=0" guest.log && exit 0
grep -q "PLV-QEMU-DONE" guest.log && die "guest tests failed"
die "the guest did not finish (qemu exit $qrc)"
