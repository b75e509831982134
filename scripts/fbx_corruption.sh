#!/usr/bin/env bash
# Corrupted-FBX measurement (issue 7.2): every load of a damaged binary FBX
# must either succeed or throw motionsim::Error -- no crash, no hang.
#
# For each of three real takes: 50 truncations (evenly spread offsets) and
# 200 byte-flip variants (1 to 8 random bytes XORed with a random non-zero
# value, fixed seeds). Each variant is loaded in its own process (the built
# motionsim_io_tests with --gtest_filter=FbxCorruptionProbe.*) under a 5 s
# timeout. Variants are written to a temporary directory, removed at the end
# unless KEEP=1.
#
# Usage: scripts/fbx_corruption.sh [build-dir]   (default: build-fbx)
# Env:   TAKES="a.fbx b.fbx c.fbx"  TRUNCATIONS=50  FLIPS=200  JOBS=2  KEEP=0
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build-fbx}"
[[ "$build" = /* ]] || build="$root/$build"
binary="$build/tests/io/motionsim_io_tests"
data="$root/../shared/data/bcu-mocap/fbx"
takes=(${TAKES:-1_Punch_1_Kick_02.fbx Walk_01.fbx Dance_01.fbx})
truncations="${TRUNCATIONS:-50}"
flips="${FLIPS:-200}"
jobs="${JOBS:-2}"

[[ -x "$binary" ]] || { echo "fbx_corruption: build motionsim_io_tests first ($binary missing)" >&2; exit 2; }
[[ -d "$data" ]] || { echo "fbx_corruption: data folder $data missing" >&2; exit 2; }

work="$(mktemp -d "${TMPDIR:-/tmp}/fbx-corruption.XXXXXX")"
if [[ "${KEEP:-0}" != 1 ]]; then trap 'rm -rf "$work"' EXIT; fi
# A private copy, so that rebuilding during the run does not disturb it.
cp "$binary" "$work/probe" && binary="$work/probe"

# Variants, deterministic.
python3 - "$data" "$work" "$truncations" "$flips" "${takes[@]}" <<'PY'
import os, random, sys
data, work, truncations, flips = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
for t, take in enumerate(sys.argv[5:]):
    original = open(os.path.join(data, take), "rb").read()
    stem = os.path.splitext(take)[0]
    for k in range(1, truncations + 1):
        n = len(original) * k // (truncations + 1)
        open(os.path.join(work, f"{stem}.trunc{k:03d}.fbx"), "wb").write(original[:n])
    rng = random.Random(1000 + t)
    for v in range(flips):
        b = bytearray(original)
        for _ in range(rng.randint(1, 8)):
            b[rng.randrange(len(b))] ^= rng.randint(1, 255)
        open(os.path.join(work, f"{stem}.flip{v:03d}.fbx"), "wb").write(bytes(b))
PY

probe() {
  local file="$1" out status start end
  start=$(date +%s.%N)
  set +e
  out=$(MOTIONSIM_FBX_PROBE="$file" timeout 5 "$binary" --gtest_filter='FbxCorruptionProbe.*' 2>&1)
  status=$?
  set -e
  end=$(date +%s.%N)
  local wall; wall=$(echo "$end - $start" | bc)
  local outcome seconds
  if [[ $status -eq 124 ]]; then outcome=hang; seconds=5
  elif [[ $status -ge 128 ]] || ! grep -q '^PROBE ' <<<"$out"; then outcome="crash($status)"; seconds=$wall
  else read -r _ outcome seconds < <(grep '^PROBE ' <<<"$out")
       [[ $status -eq 0 ]] || outcome="failed($outcome)"
  fi
  local message; message=$(grep '^PROBE-MESSAGE ' <<<"$out" | head -1 | cut -c15- | sed "s|$file|<file>|" || true)
  printf '%s\t%s\t%s\t%s\n' "$(basename "$file")" "$outcome" "$seconds" "$message"
}
export -f probe
export binary

ls "$work"/*.fbx | xargs -P "$jobs" -I{} bash -c 'probe "$@"' _ {} > "$work/results.tsv"

total=$(wc -l < "$work/results.tsv")
ok=$(awk -F'\t' '$2=="ok"' "$work/results.tsv" | wc -l)
rejected=$(awk -F'\t' '$2=="rejected"' "$work/results.tsv" | wc -l)
crashed=$(awk -F'\t' '$2 ~ /^crash/' "$work/results.tsv" | wc -l)
hung=$(awk -F'\t' '$2=="hang"' "$work/results.tsv" | wc -l)
other=$((total - ok - rejected - crashed - hung))
slowest=$(sort -t$'\t' -k3 -g "$work/results.tsv" | tail -1)
echo "variants: $total (takes: ${takes[*]}; $truncations truncations + $flips flips each)"
echo "loaded ok: $ok  rejected with motionsim::Error: $rejected  crashed: $crashed  hung (>5 s): $hung  other failures: $other"
echo "slowest load: $(cut -f1,3 <<<"$slowest" | tr '\t' ' ') s"
echo "rejections by reason (top 10):"
awk -F'\t' '$2=="rejected"{sub(/ at byte [0-9]+/, " at byte N", $4); gsub(/[0-9]+/, "N", $4); print $4}' "$work/results.tsv" \
  | sort | uniq -c | sort -rn | head -10
if [[ $crashed -gt 0 || $hung -gt 0 || $other -gt 0 ]]; then
  echo "FAILURES:"; awk -F'\t' '$2!="ok" && $2!="rejected"' "$work/results.tsv"
  exit 1
fi
