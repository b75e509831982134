#!/usr/bin/env bash
# Builds one libFuzzer target with clang and runs it for a while.
#
#   scripts/fuzz.sh TARGET SECONDS      TARGET: fuzz_bvh | fuzz_joint_map | fuzz_joint_resolver | fuzz_fbx | fuzz_fbx_ascii | fuzz_index
#
# - Configures build-fuzz (clang, -DMOTIONSIM_FUZZ=ON, the library compiled
#   with -fsanitize=fuzzer-no-link,address,undefined through CMAKE_CXX_FLAGS).
# - The working corpus lives in build-fuzz/corpus/TARGET (kept between runs,
#   never in the source tree), seeded from fuzz/corpus/TARGET. For fuzz_fbx a
#   few of the real takes in ../shared/data/bcu-mocap/fbx are copied into a
#   temporary seed folder for this run only (FUZZ_FBX_SEEDS, default 3, the
#   smallest files); they are never copied into the project. For
#   fuzz_fbx_ascii the same takes are converted to ASCII FBX
#   (scripts/fbx_binary_to_ascii.py, arrays cut to 3 keys, unused
#   properties left out) into that folder.
# - One process, one thread (libFuzzer's default in-process mode: -jobs/-workers
#   would fork a child and hide its output in fuzz-N.log), -rss_limit_mb=2048,
#   -timeout=5.
# - Crashes, timeouts and out-of-memory inputs go to fuzz/crashes/TARGET/; each
#   is then minimized (-minimize_crash=1) to fuzz/crashes/TARGET/minimized-*.
#   After a crash fuzzing resumes until SECONDS are used up or FUZZ_MAX_CRASHES
#   (default 3) crashes were found.
# - Prints the total fuzzing time, executions and executions per second.
set -euo pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: $0 TARGET SECONDS   (TARGET: fuzz_bvh, fuzz_joint_map, fuzz_joint_resolver, fuzz_fbx, fuzz_fbx_ascii, fuzz_index)" >&2
  exit 1
fi
target=$1
seconds=$2
case "$target" in
  fuzz_bvh | fuzz_joint_resolver) dict=bvh.dict ;;
  fuzz_joint_map) dict=joint_map.dict ;;
  fuzz_fbx | fuzz_fbx_ascii) dict=fbx.dict ;;
  fuzz_index) dict=index.dict ;;
  *) echo "$0: unknown target '$target'" >&2; exit 1 ;;
esac
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || [[ "$seconds" -lt 1 ]]; then
  echo "$0: SECONDS must be a positive whole number, got '$seconds'" >&2
  exit 1
fi

root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build-fuzz
max_crashes=${FUZZ_MAX_CRASHES:-3}
fbx_seed_count=${FUZZ_FBX_SEEDS:-3}
jobs=${BUILD_JOBS:-2}

if [[ ! -f $build/CMakeCache.txt ]]; then
  cmake -S "$root" -B "$build" \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_COMPILER=clang++ \
    "-DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer" \
    -DMOTIONSIM_FUZZ=ON -DMOTIONSIM_BUILD_TESTS=OFF -DMOTIONSIM_BUILD_BENCHMARKS=OFF
fi
cmake --build "$build" --target "$target" -j"$jobs"

corpus=$build/corpus/$target
crashes=$root/fuzz/crashes/$target
logs=$build/logs
mkdir -p "$corpus" "$crashes" "$logs"
cp -n "$root/fuzz/corpus/$target"/* "$corpus"/ 2>/dev/null || true

seed_dirs=()
tmp_seeds=
cleanup() { [[ -n $tmp_seeds ]] && rm -rf "$tmp_seeds"; return 0; }
trap cleanup EXIT
if [[ $target == fuzz_fbx || $target == fuzz_fbx_ascii ]]; then
  data=$root/../shared/data/bcu-mocap/fbx
  if [[ -d $data ]]; then
    tmp_seeds=$(mktemp -d /tmp/motionsim-fbx-seeds-XXXXXX)
    # The smallest takes: every mutation rereads the whole input.
    ls -S "$data"/*.fbx | tail -n "$fbx_seed_count" | while read -r f; do
      if [[ $target == fuzz_fbx ]]; then
        cp "$f" "$tmp_seeds"/
      else
        python3 "$root/scripts/fbx_binary_to_ascii.py" "$f" "$tmp_seeds/$(basename "$f" .fbx)_ascii.fbx" 3 compact
      fi
    done
    seed_dirs+=("$tmp_seeds")
  else
    echo "$0: $data not found; fuzzing $target from the hand-written seeds only" >&2
  fi
fi

asan_options="abort_on_error=1:detect_leaks=1:symbolize=1"
export ASAN_OPTIONS=${ASAN_OPTIONS:-$asan_options}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/fuzz/lsan.supp:print_suppressions=0}

start=$(date +%s)
total_runs=0
found=0
run=0
while :; do
  now=$(date +%s)
  left=$((seconds - (now - start)))
  [[ $left -gt 0 ]] || break
  run=$((run + 1))
  log=$logs/$target-$(date +%Y%m%d-%H%M%S)-$run.log
  before=$(ls "$crashes" | grep -c -E '^(crash|oom|timeout|leak)-' || true)
  set +e
  "$build/fuzz/$target" "$corpus" "${seed_dirs[@]}" \
    -dict="$root/fuzz/$dict" -max_total_time="$left" -rss_limit_mb=2048 -timeout=5 \
    -artifact_prefix="$crashes/" -print_final_stats=1 2>&1 | tee "$log" | grep -E '^(#[0-9]+.*(pulse|DONE|NEW)|==[0-9]+==ERROR|SUMMARY|stat::|artifact_prefix|Test unit written)' | grep -v -E '\sNEW\s' || true
  set -e
  runs=$(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}' | tail -n1)
  total_runs=$((total_runs + ${runs:-0}))
  after=$(ls "$crashes" | grep -c -E '^(crash|oom|timeout|leak)-' || true)
  if [[ $after -gt $before ]]; then
    found=$((found + after - before))
    echo "$0: crash found (log: $log)"
    [[ $found -lt $max_crashes ]] || break
  else
    break
  fi
  seed_dirs=()  # the takes were read once; later runs start from the working corpus
done
elapsed=$(( $(date +%s) - start ))

# Minimize every artifact not minimized yet.
for artifact in "$crashes"/crash-* "$crashes"/oom-* "$crashes"/timeout-* "$crashes"/leak-*; do
  [[ -e $artifact ]] || continue
  name=$(basename "$artifact")
  out=$crashes/minimized-$name
  [[ -e $out ]] && continue
  echo "$0: minimizing $name"
  "$build/fuzz/$target" -minimize_crash=1 -max_total_time=120 -rss_limit_mb=2048 -timeout=5 \
    -exact_artifact_path="$out" "$artifact" >"$logs/minimize-$name.log" 2>&1 || true
  [[ -e $out ]] || cp "$artifact" "$out"
done

rate=0
[[ $elapsed -gt 0 ]] && rate=$((total_runs / elapsed))
echo "$0: $target fuzzed ${elapsed}s, ${total_runs} executions, ${rate} exec/s, ${found} crash(es) in $crashes"
