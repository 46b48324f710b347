#!/usr/bin/env bash
# Build every fuzz target on the *stable* toolchain with libFuzzer's coverage instrumentation
# (the same rustc flags `cargo fuzz build --sanitizer none` sets; none of them needs nightly),
# then run each one for a short time over a scratch copy of its seed corpus and regressions.
# A crash, panic, timeout or out-of-memory in any target fails the script (libFuzzer exits
# non-zero). Used by .ci/run; usable by hand:
#
#   fuzz/smoke.sh                 # build + 10 s per target
#   FUZZ_SECONDS=60 fuzz/smoke.sh # longer runs
#   FUZZ_SECONDS=0 fuzz/smoke.sh  # build only
#
# Differences from `cargo fuzz build` (and why):
# - codegen units stay at cargo's default instead of 1: the build is about twice as fast on two
#   cores and a smoke run does not need cargo-fuzz's last factor in executions per second;
# - its own target directory (target/fuzz-stable), so it never invalidates the nightly build in
#   fuzz/target.
set -euo pipefail
cd "$(dirname "$0")"

seconds="${FUZZ_SECONDS:-10}"
# libfuzzer-sys compiles libFuzzer (C++): without a compiler the build cannot work. Say so loudly
# and skip rather than fail the whole CI run on a machine without one.
if ! command -v "${CXX:-c++}" >/dev/null 2>&1 && ! command -v g++ >/dev/null 2>&1 \
    && ! command -v clang++ >/dev/null 2>&1; then
  echo "fuzz smoke: SKIPPED: no C++ compiler (c++, g++ or clang++; or set CXX) for libFuzzer" >&2
  exit 0
fi
host="$(rustc -vV | sed -n 's/^host: //p')"
target_dir="$(pwd)/../target/fuzz-stable"

# `--target` keeps RUSTFLAGS away from build scripts and proc macros (which must not be
# instrumented: they would not link without libFuzzer).
export RUSTFLAGS="-Cpasses=sancov-module \
 -Cllvm-args=-sanitizer-coverage-level=4 \
 -Cllvm-args=-sanitizer-coverage-inline-8bit-counters \
 -Cllvm-args=-sanitizer-coverage-pc-table \
 -Cllvm-args=-sanitizer-coverage-trace-compares \
 -Cllvm-args=-sanitizer-coverage-stack-depth \
 -Cllvm-args=-simplifycfg-branch-fold-threshold=0 \
 --cfg fuzzing"
start=$(date +%s)
cargo build --locked --release --target "$host" --target-dir "$target_dir" --bins
echo "fuzz smoke: built $(grep -c '^\[\[bin\]\]' Cargo.toml) targets in $(($(date +%s) - start)) s"

[ "$seconds" -gt 0 ] || exit 0
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
for src in fuzz_targets/*.rs; do
  t="$(basename "$src" .rs)"
  mkdir -p "$scratch/corpus/$t" "$scratch/artifacts/$t"
  cp corpus/"$t"/seed-* "$scratch/corpus/$t/"
  if [ -d "regressions/$t" ]; then cp regressions/"$t"/* "$scratch/corpus/$t/"; fi
  log="$scratch/$t.log"
  if ! "$target_dir/$host/release/$t" "$scratch/corpus/$t" \
      -max_len=4096 -timeout=10 -rss_limit_mb=4096 -max_total_time="$seconds" \
      -print_final_stats=1 -artifact_prefix="$scratch/artifacts/$t/" >"$log" 2>&1; then
    tail -n 60 "$log"
    echo "fuzz smoke: target $t FAILED; the input is in the log above (artifact_prefix)" >&2
    for a in "$scratch/artifacts/$t"/*; do
      [ -f "$a" ] && { echo "--- $a (base64):"; base64 "$a"; }
    done
    exit 1
  fi
  runs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")"
  echo "fuzz smoke: $t: ${runs:-?} executions in ${seconds} s, no crash"
done
