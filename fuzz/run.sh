#!/usr/bin/env bash
# Runs every libFuzzer target of a fuzz build for a bounded time (docs/fuzzing.md).
#
#   fuzz/run.sh BUILD_DIR SECONDS JOBS
#
# For each BUILD_DIR/fuzz_<name> it fills BUILD_DIR/corpus/fuzz_<name> with the committed seeds of
# fuzz/corpus/fuzz_<name>/ and with the first 64 KiB of matching real files from ../shared/data/real
# beside the repository (skipped when that folder is absent), then fuzzes for SECONDS with JOBS
# targets at a time. Logs go to BUILD_DIR/logs/<target>.log, crash inputs to
# BUILD_DIR/artifacts/<target>/. Prints one line per target and exits 1 when any target crashed.
set -euo pipefail

if [[ $# -ne 3 ]]; then
  echo "usage: $0 BUILD_DIR SECONDS JOBS" >&2
  exit 2
fi
build_dir=$(cd "$1" && pwd)
seconds=$2
jobs=$3
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
real="$repo/../shared/data/real"
max_len=65536

# Real files that seed a target: "PREFIX_BYTE GLOB..." (PREFIX_BYTE "-" for none; the image-log
# target takes a selector byte before the file, see fuzz/fuzz_sonar_image_log.cpp).
real_seeds() {
  case "$1" in
    fuzz_kitti) echo "- kitti_seq07/*.bin kitti_seq07/*.txt kitti_poses/0[07].txt kitti_poses/0[07]_times.txt kitti_poses/calib_*.txt" ;;
    fuzz_pcd) echo "- pcl_bunny/*.pcd" ;;
    fuzz_oculus) echo "- oculus_m1200d/*.raw" ;;
    fuzz_csv_text) echo "- libpointmatcher_car/*.csv libpointmatcher_car/icp_data/default[A-D]*.ref_trans" ;;
    fuzz_sonar_image_log) echo "2 aris_marine_debris/turntable-cropped/can/*.png aris_marine_debris/watertank-cropped/*/*-000.png" ;;
    *) echo "-" ;;
  esac
}

seed_corpus() {
  local target=$1 corpus="$build_dir/corpus/$1"
  mkdir -p "$corpus"
  if [[ -d "$repo/fuzz/corpus/$target" ]]; then
    find "$repo/fuzz/corpus/$target" -type f -exec cp -f {} "$corpus/" \;
  fi
  if [[ "$target" == fuzz_scenario ]]; then
    local f
    for f in "$repo"/scenarios/*/*.yaml; do
      [[ -f "$f" ]] && head -c "$max_len" "$f" > "$corpus/repo-$(basename "$(dirname "$f")")-$(basename "$f")"
    done
  fi
  [[ -d "$real" ]] || return 0
  local spec prefix pattern f name
  spec=$(real_seeds "$target")
  prefix=${spec%% *}
  for pattern in ${spec#* }; do
    [[ "$pattern" == "-" ]] && continue
    for f in "$real"/$pattern; do
      [[ -f "$f" ]] || continue
      name="real-$(echo "${f#"$real"/}" | tr '/' '_')"
      if [[ "$prefix" == "-" ]]; then
        head -c "$max_len" "$f" > "$corpus/$name"
      else
        { printf "\\x$(printf '%02x' "$prefix")"; head -c "$((max_len - 1))" "$f"; } > "$corpus/$name"
      fi
    done
  done
}

run_target() {
  local target=$1
  local log="$build_dir/logs/$target.log" artifacts="$build_dir/artifacts/$target/"
  local tmp="$build_dir/tmp/$target"
  rm -rf "$artifacts" "$tmp"
  mkdir -p "$artifacts" "$tmp"
  local rc=0
  TMPDIR="$tmp" ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}" \
  UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}" \
    "$build_dir/$target" -max_total_time="$seconds" -max_len="$max_len" -rss_limit_mb=2048 \
      -timeout=10 -print_final_stats=1 -artifact_prefix="$artifacts" \
      "$build_dir/corpus/$target" > "$log" 2>&1 || rc=$?
  echo "$rc" > "$build_dir/logs/$target.rc"
}

summary() {
  local target=$1 log="$build_dir/logs/$1.log"
  local rc runs rate cov0 cov1 result artifact
  rc=$(cat "$build_dir/logs/$target.rc")
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  cov0=$(sed -n 's/.*INITED cov: \([0-9]*\).*/\1/p' "$log" | head -1)
  cov1=$(sed -n 's/^#[0-9]*.* cov: \([0-9]*\).*/\1/p' "$log" | tail -1)
  artifact=$(find "$build_dir/artifacts/$target" -type f | head -1)
  if [[ "$rc" == 0 && -z "$artifact" ]]; then
    result=ok
  else
    result="CRASH (exit $rc) ${artifact:-see $log}"
  fi
  printf '%-24s runs %-9s exec/s %-7s cov %s -> %s (+%s)  %s\n' "$target" "${runs:-?}" \
    "${rate:-?}" "${cov0:-?}" "${cov1:-?}" "$(( ${cov1:-0} - ${cov0:-0} ))" "$result"
  [[ "$result" == ok ]]
}

mkdir -p "$build_dir/logs" "$build_dir/artifacts" "$build_dir/corpus"
targets=()
for exe in "$build_dir"/fuzz_*; do
  [[ -x "$exe" && -f "$exe" ]] && targets+=("$(basename "$exe")")
done
if [[ ${#targets[@]} -eq 0 ]]; then
  echo "no fuzz_* executables in $build_dir (build the fuzz project first)" >&2
  exit 2
fi

start=$(date +%s)
for target in "${targets[@]}"; do seed_corpus "$target"; done
running=0
for target in "${targets[@]}"; do
  if (( running >= jobs )); then
    wait -n || true
    running=$((running - 1))
  fi
  run_target "$target" &
  running=$((running + 1))
done
wait

failed=0
for target in "${targets[@]}"; do summary "$target" || failed=1; done
echo "fuzzed ${#targets[@]} targets for ${seconds} s each, ${jobs} at a time, in $(( $(date +%s) - start )) s"
exit "$failed"
