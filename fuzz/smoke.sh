#!/usr/bin/env bash
# Fuzz smoke test (run by .ci/run): builds the five cargo-fuzz targets once, replays the
# committed regressions (fuzz/regressions/<target>/), then fuzzes each target for a few
# seconds on its seed corpus. Exits non-zero when any target crashes, hangs or fails to build.
#
#   bash fuzz/smoke.sh              # FUZZ_SMOKE_SECS=4 seconds a target
#
# Seeds: the committed bad-input corpus for the JSON readers, the corpora written by seed.py
# (fuzz/corpus/, ignored by git) for the others. New inputs found go to a temporary folder,
# never into a committed one. Works on a fresh clone; installs cargo-fuzz when missing.
set -euo pipefail
cd "$(dirname "$0")"

SECS="${FUZZ_SMOKE_SECS:-4}"
TARGETS=(instance_from_json plan_from_json geometry_overlap import_trlb_pair import_hetetoro)
# The targets are safe Rust: AddressSanitizer would only double build and run times. Same flags
# for build and run, so `cargo fuzz run` does not rebuild.
FLAGS=(--sanitizer none)
export RUSTC_BOOTSTRAP=1 # cargo fuzz passes nightly-only flags; allowed on stable this way

start=$SECONDS
if ! cargo fuzz --version >/dev/null 2>&1; then
  echo "fuzz smoke: installing cargo-fuzz"
  cargo install cargo-fuzz --locked
fi
installed=$SECONDS

cargo fuzz build "${FLAGS[@]}"
built=$SECONDS

python3 seed.py

scratch="$(mktemp -d)"
# The panic message and libFuzzer's summary of a failed run.
report() {
  grep -A 12 -E "panicked at|ERROR: libFuzzer" "$1" | head -n 40 >&2 || true
  grep -E "^(SUMMARY|Running:|Test unit written)" "$1" >&2 || true
}
trap 'rm -rf "$scratch"' EXIT
failed=()
for t in "${TARGETS[@]}"; do
  case "$t" in
    instance_from_json | plan_from_json) seeds=../crates/trlb-cli/tests/bad-input ;;
    *) seeds="corpus/$t" ;;
  esac
  case "$t" in
    geometry_overlap) max_len=1024 ;;
    *) max_len=65536 ;;
  esac
  # Regressions: libFuzzer runs the files it is given once each, and fails on a crash.
  if compgen -G "regressions/$t/*" >/dev/null; then
    if cargo fuzz run "${FLAGS[@]}" "$t" regressions/"$t"/* -- -timeout=10 \
      >"$scratch/$t.regressions.log" 2>&1; then
      echo "fuzz smoke: $t ok on $(find regressions/"$t" -type f | wc -l) regression file(s)"
    else
      echo "fuzz smoke: $t FAILED on a regression:" >&2
      report "$scratch/$t.regressions.log"
      failed+=("$t (regressions)")
    fi
  fi
  mkdir -p "$scratch/$t"
  if cargo fuzz run "${FLAGS[@]}" "$t" "$scratch/$t" "$seeds" -- \
    -max_total_time="$SECS" -timeout=10 -max_len="$max_len" \
    -artifact_prefix="$scratch/$t-" >"$scratch/$t.log" 2>&1; then
    echo "fuzz smoke: $t ok: $(grep -E '^Done [0-9]+ runs' "$scratch/$t.log" || true)"
  else
    echo "fuzz smoke: $t FAILED:" >&2
    report "$scratch/$t.log"
    for a in "$scratch/$t"-*; do
      [ -e "$a" ] || continue
      mkdir -p artifacts/"$t"
      cp "$a" artifacts/"$t"/
      echo "fuzz smoke: input kept as fuzz/artifacts/$t/$(basename "$a")" >&2
    done
    failed+=("$t")
  fi
done

echo "fuzz smoke: install $((installed - start)) s, build $((built - installed)) s," \
  "runs $((SECONDS - built)) s"
if [ "${#failed[@]}" -gt 0 ]; then
  echo "fuzz smoke: FAILED: ${failed[*]}" >&2
  exit 1
fi
