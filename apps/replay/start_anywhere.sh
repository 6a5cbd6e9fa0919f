#!/usr/bin/env bash
# Issue 14's "start anywhere" acceptance (docs/init.md, "Start anywhere"): plv_replay --start S for
# S = 0, 2, ..., 14 s (or the starts given) with --init dynamic (or INIT), and the table of the
# initialization time, the errors at the initialization instant against the ground truth and the SE3 ATE
# over the initialized part. Exit status 0 when at least 7/8 of the starts (the same fraction of other
# start lists) initialized within 2.0 s of data and every initialized start has ATE <= 0.15 m.
#
#   apps/replay/start_anywhere.sh DATASET OUT_DIR [INIT [S ...]]
# e.g. apps/replay/start_anywhere.sh ../shared/data/euroc/MH_05_difficult_clip /tmp/sa dynamic
set -u
dataset=${1:?dataset folder}
out=${2:?output folder}
init=${3:-dynamic}
shift $(( $# >= 3 ? 3 : $# ))
starts=("$@")
[ ${#starts[@]} -eq 0 ] && starts=(0 2 4 6 8 10 12 14)
replay=${PLV_REPLAY:-build/host/apps/plv_replay}
max_init_s=2.0
max_ate_m=0.15
mkdir -p "$out"
printf '| start S [s] | init | t_init - S [s] | attempts | gravity err [deg] | velocity err [m/s] | scale err [%%] | ATE SE3 [m] | refusals |\n'
printf '|---|---|---|---|---|---|---|---|---|\n'
ok_starts=0
ate_fail=0
for s in "${starts[@]}"; do
  d="$out/start_$s"
  "$replay" --dataset "$dataset" --init "$init" --start "$s" --out "$d" >"$d.log" 2>&1
  if [ ! -f "$d/summary.json" ]; then
    printf '| %s | failed (see %s.log) | | | | | | | |\n' "$s" "$d"
    continue
  fi
  # The first frame the engine receives is the first one at or after S: t_s counts from it.
  row=$(jq -r --argjson mi "$max_init_s" --argjson ma "$max_ate_m" '
    def f(x; n): if x == null then "-" else (x * pow(10; n) | round / pow(10; n) | tostring) end;
    .init as $i | ($i.at_init_vs_ground_truth // {}) as $e |
    [ ($i.mode // "never"), f($i.t_s; 2), ($i.attempts | tostring),
      f($e.gravity_error_deg; 2), f($e.speed_error_m_s; 3), f($e.scale_error_pct; 1), f(.ate_se3_m; 3),
      ($i.refusals | to_entries | map("\(.key) \(.value)") | join(", ")),
      (if $i.mode != null and $i.t_s <= $mi then "in_time" else "late" end),
      (if $i.mode != null and (.ate_se3_m == null or .ate_se3_m > $ma) then "ate_fail" else "ate_ok" end) ]
    | join("|")' "$d/summary.json")
  IFS='|' read -r mode t att grav vel scale ate refusals in_time ate_ok <<<"$row"
  printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s |\n' "$s" "$mode" "$t" "$att" "$grav" "$vel" "$scale" "$ate" "$refusals"
  [ "$in_time" = in_time ] && ok_starts=$((ok_starts + 1))
  [ "$ate_ok" = ate_fail ] && ate_fail=$((ate_fail + 1))
done
n=${#starts[@]}
need=$(( (7 * n + 7) / 8 ))
echo
echo "initialized within ${max_init_s} s: ${ok_starts}/${n} (need ${need}); initialized starts over ATE ${max_ate_m} m: ${ate_fail}"
[ "$ok_starts" -ge "$need" ] && [ "$ate_fail" -eq 0 ]
