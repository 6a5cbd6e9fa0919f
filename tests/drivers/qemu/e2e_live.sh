#!/bin/sh
# End to end in the QEMU guest, on vivid (the camera) and vcan0 (plv_can_imu_sender feeding a generated
# 200 Hz IMU CSV in the PLV IMU-over-CAN protocol; the sender is stopped when plv_live ends):
#  1. plv_live --record-only for 3 s: the ASL recording's layout and counts are checked.
#  2. when /opt/e2e_mode says "estimator" (the aarch64 guest runs the cross build's plv_live, the one the
#     bundle installs): plv_live with the estimator for 10 s on a camera and an IMU at rest (vivid's
#     16x16 checkerboard, the IMU stream of static_imu0.yaml's noise): it must initialize, stream poses
#     with their health, count the frames it drops (the emulated CPU is slow), lose no IMU sample, write
#     its latency report and exit 0. Timings are not checked (TCG emulation).
# The x86_64 guest's plv_live is the static record-only build: /opt/e2e_mode says "record-only".
set -u
fail() { echo "E2E FAIL: $*"; exit 1; }
[ -e /dev/video0 ] && [ -e /sys/class/net/vcan0 ] || { echo "E2E SKIP: no vivid or vcan0"; exit 0; }
mode=record-only
[ -f /opt/e2e_mode ] && mode=$(cat /opt/e2e_mode)

# ---- 1. record-only ----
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
echo "E2E record-only OK"
[ "$mode" = estimator ] || { echo "E2E OK (record-only: this plv_live has no estimator)"; exit 0; }

# ---- 2. the estimator at rest ----
# The IMU at rest (static_imu0.yaml): specific force +g along x (x up), no rotation, white noise of the
# calibration's densities: sigma = density * sqrt(200 Hz) per sample, 1.6968e-4 * 14.142 = 2.3997e-3 rad/s
# and 2.0e-3 * 14.142 = 2.8284e-2 m/s^2 (the guest's busybox awk has no math library: the noise is the
# sum of 12 uniforms minus 6, mean 0 and variance 1; fixed seed). 20 s of samples, more than the run
# needs (the sender is stopped when plv_live ends).
awk 'function n01(   k, s) { s = -6; for (k = 0; k < 12; k++) s += rand(); return s }
     BEGIN { srand(15); sg = 2.3997e-3; sa = 2.8284e-2;
             print "#timestamp [ns],w_x,w_y,w_z,a_x,a_y,a_z";
             for (i = 0; i < 4000; i++)
               printf "%.0f,%.8f,%.8f,%.8f,%.6f,%.6f,%.6f\n", 2000000000 + i * 5000000, sg * n01(), sg * n01(),
                      sg * n01(), 9.81 + sa * n01(), sa * n01(), sa * n01() }' >/tmp/imu_rest.csv
# vivid's default pattern (colour bars) has vertical edges and no corners: the front end finds no
# points to track, so no standstill can be seen in the images. The 16x16 checkerboard is a textured
# static scene (corners every 16 px); the OSD counters keep changing a corner of the image, so the
# frozen-camera check (identical frames) does not fire. Start-of-exposure stamps (about 1 ms old at
# dequeue) instead of vivid's end-of-frame ones, which can lie ahead of the dequeue time.
cat >/tmp/live_est.yaml <<YAML
camera:
  device: /dev/video0
  width: 320
  height: 180
  fps: 10
  format: GREY
  controls: Test Pattern=16x16 Checkers; OSD Text Mode=Counters Only; Timestamp Source=Start of Exposure
  calibration: /opt/vivid_cam0.yaml
imu:
  type: can
  interface: vcan0
  fd: true
  calibration: /opt/static_imu0.yaml
run:
  duration_s: 10
  rate_hz: 100
  out: /tmp/est
YAML
# The load is kept low enough for the emulated CPUs (which the sender, the IMU thread, the front end and
# the estimator share, and which a busy CI host slows further) to keep the IMU stream within the live
# checks' 1 s clock-domain bound: 10 fps (the front end takes ~40 ms per frame under TCG), a 100 Hz
# estimator loop, CAN FD (one frame per sample instead of three), no concurrent timer-jitter thread
# (1 kHz wake-ups). The sender stands in for the sensor, whose clock does not share the board's CPU, and
# plv_live's IMU thread is the one plv_live --rt puts first: both run at nice -20 (the guest's busybox
# has renice, no chrt). The sender starts once plv_live's pipeline runs (its plv-imu thread exists), so
# the start-up (loading the shared libraries, opening the devices) does not stall the first samples;
# the frames before the first IMU sample are dropped and reported (imu_starts_after_camera).
/opt/plv_live /tmp/live_est.yaml --no-jitter >/tmp/est.log 2>&1 &
live=$!
imu_tid=""
for i in $(seq 100); do
  for t in /proc/"$live"/task/*; do
    [ "$(cat "$t/comm" 2>/dev/null)" = plv-imu ] && imu_tid=${t##*/}
  done
  [ -n "$imu_tid" ] || ! kill -0 "$live" 2>/dev/null && break
  sleep 0.1
done
[ -n "$imu_tid" ] || echo "E2E WARNING: no plv-imu thread in plv_live (pid $live)"
[ -n "$imu_tid" ] && { renice -n -20 -p "$imu_tid" >/dev/null || echo "E2E WARNING: renice of plv-imu failed"; }
/opt/plv_can_imu_sender --iface vcan0 --fd --csv /tmp/imu_rest.csv >/tmp/sender_est.log 2>&1 &
sender=$!
renice -n -20 -p "$sender" >/dev/null || echo "E2E WARNING: renice of the sender failed"
wait "$live"
rc=$?
kill "$sender" 2>/dev/null
wait "$sender" 2>/dev/null
cat /tmp/est.log
echo "sender:"; cat /tmp/sender_est.log
echo "summary.json:"; cat /tmp/est/summary.json 2>/dev/null
[ "$rc" -eq 0 ] || fail "plv_live (estimator) exit $rc"
grep -q "camera controls set: Test Pattern=" /tmp/est.log || fail "the camera controls were not reported"
grep -q "estimator: filter started" /tmp/est.log || fail "the filter did not start (static initialization at rest)"
grep -q '"mode": "static"' /tmp/est/summary.json || fail "summary.json: the start was not the static initialization"
# Poses with their health: one poses_health.csv row (t_ns,state,reason) per poses.tum pose.
poses=$(grep -vc '^#' /tmp/est/poses.tum)
rows=$(($(wc -l </tmp/est/poses_health.csv) - 1))
[ "$poses" -gt 0 ] || fail "no pose published"
[ "$rows" -eq "$poses" ] || fail "$rows health rows for $poses poses"
awk -F, 'NR > 1 && $2 != "ok" && $2 != "degraded" && $2 != "lost" { bad = 1 } END { exit bad }' /tmp/est/poses_health.csv ||
  fail "a pose without a health state in poses_health.csv"
ok=$(awk -F, 'NR > 1 && $2 == "ok"' /tmp/est/poses_health.csv | wc -l)
grep -q "pose stream: $poses poses in /tmp/est/poses.tum, health in poses_health.csv: $ok ok" /tmp/est.log ||
  fail "the summary's pose stream line does not match poses.tum / poses_health.csv"
grep -q "health ok\|health degraded\|health lost" /tmp/est.log || fail "no status line carries the health"
# Frame drops: counted and reported (the pipeline's summary line and summary.json); IMU: nothing lost.
line=$(grep "  pipeline: " /tmp/est.log) || fail "no pipeline summary line"
echo "$line" | grep -q "drops: [0-9]* frames (no pool buffer), [0-9]* packets (estimator behind)" ||
  fail "the pipeline's drop counters are not reported"
echo "$line" | grep -q "overflows: 0 IMU rings, 0 IMU queues" || fail "IMU samples were lost in the pipeline: $line"
grep -q '"imu_rings": 0' /tmp/est/summary.json || fail "summary.json: IMU ring overflows"
grep -q '"imu_queues": 0' /tmp/est/summary.json || fail "summary.json: IMU queue overflows"
grep -q '"pool": [0-9]' /tmp/est/summary.json || fail "summary.json: no frame drop counter"
grep "  imu " /tmp/est.log | grep -q " 0 dropped" || fail "the CAN IMU source dropped samples"
# The latency report.
grep -q "  stage " /tmp/est.log || fail "no latency table"
[ -s /tmp/est/latency.csv ] || fail "no latency.csv"
grep -q '"ok": true' /tmp/est/summary.json || fail "summary.json: ok is not true"
frames=$(grep -o '"frames_read": [0-9]*' /tmp/est/summary.json | grep -o '[0-9]*$')
updated=$(grep -o '"frames_updated": [0-9]*' /tmp/est/summary.json | grep -o '[0-9]*$')
echo "E2E estimator: $frames frames read, $updated updated, $poses poses ($ok ok); $line"
echo "E2E OK"
