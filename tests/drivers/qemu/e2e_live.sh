#!/bin/sh
# End to end in the QEMU guest: plv_live --record-only (the static guest build has no estimator) records vivid's camera and a CAN IMU that plv_can_imu_sender
# feeds over vcan0 from a generated ASL imu0/data.csv (30 s at 200 Hz, stopped when plv_live ends); the recording's layout and counts are checked.
set -u
fail() { echo "E2E FAIL: $*"; exit 1; }
[ -e /dev/video0 ] && [ -e /sys/class/net/vcan0 ] || { echo "E2E SKIP: no vivid or vcan0"; exit 0; }
awk 'BEGIN { print "#timestamp [ns],w_x,w_y,w_z,a_x,a_y,a_z";
             for (i = 0; i < 6000; i++) printf "%.0f,%.6f,0.01,-0.02,0.1,0.2,9.81\n", 1000000000 + i * 5000000, i * 0.001 }' \
  >/tmp/imu.csv
cat >/tmp/live.yaml <<YAML
camera:
  device: /dev/video0
  width: 320
  height: 180
  fps: 25
  format: GREY
imu:
  type: can
  interface: vcan0
run:
  duration_s: 3
YAML
/opt/plv_can_imu_sender --iface vcan0 --csv /tmp/imu.csv >/tmp/sender.log 2>&1 &
sender=$!
/opt/plv_live /tmp/live.yaml --record-only --record /tmp/rec >/tmp/live.log 2>&1
rc=$?
kill "$sender" 2>/dev/null
wait "$sender" 2>/dev/null
cat /tmp/live.log
echo "sender:"; cat /tmp/sender.log
[ "$rc" -eq 0 ] || fail "plv_live exit $rc"
imu=$(($(wc -l </tmp/rec/mav0/imu0/data.csv) - 1))
cam=$(($(wc -l </tmp/rec/mav0/cam0/data.csv) - 1))
pngs=$(ls /tmp/rec/mav0/cam0/data | wc -l)
echo "E2E recorded: $imu IMU rows, $cam camera rows, $pngs PNG files"
[ "$imu" -ge 300 ] || fail "too few IMU rows ($imu; 3 s at 200 Hz is 600)"
[ "$cam" -ge 10 ] || fail "too few images ($cam; 3 s at 25 fps is 75, less under emulation)"
[ "$pngs" -eq "$cam" ] || fail "$pngs PNG files for $cam rows"
first=$(ls /tmp/rec/mav0/cam0/data | head -n 1)
head -c 8 "/tmp/rec/mav0/cam0/data/$first" | od -An -tx1 | grep -q "89 50 4e 47 0d 0a 1a 0a" || fail "$first is not a PNG"
for f in /tmp/rec/mav0/imu0/data.csv /tmp/rec/mav0/cam0/data.csv; do
  awk -F, 'NR > 1 { if ($1 + 0 <= last) { bad = 1 }; last = $1 + 0 } END { exit bad }' "$f" ||
    fail "timestamps in $f do not increase"
done
echo "E2E OK"
