#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) and runs each on a copy of its committed seed corpus for
# FUZZ_SECONDS (default 60). Fails on any finding (crash, sanitizer report, leak, timeout); the input that
# caused it is left in build/fuzz/findings/. Installs clang if missing.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${FUZZ_SECONDS:-60}"
if ! command -v clang++-14 >/dev/null || [ ! -e /usr/lib/llvm-14/lib/clang/14.0.6/lib/linux/libclang_rt.fuzzer-x86_64.a ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends clang-14 libclang-rt-14-dev
fi
CC=clang-14 CXX=clang++-14 cmake -S . -B build/fuzz -G Ninja -DSCPCORE_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build/fuzz --target fuzz_state fuzz_model fuzz_batch
export LSAN_OPTIONS="suppressions=$PWD/cpp/tests/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
mkdir -p build/fuzz/findings
for target in fuzz_state fuzz_model fuzz_batch; do
  corpus="build/fuzz/corpus/$target"
  rm -rf "$corpus" && mkdir -p "$corpus" && cp cpp/fuzz/corpus/"$target"/* "$corpus"/
  echo "== $target: ${seconds} s"
  # -timeout: one input taking longer than 20 s is a finding; stats go to the log, summarised below.
  if ! "build/fuzz/$target" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=6144 -print_final_stats=1 \
      -artifact_prefix="build/fuzz/findings/$target-" "$corpus" > "build/fuzz/$target.log" 2>&1; then
    tail -60 "build/fuzz/$target.log"
    echo "$target: FINDING (input in build/fuzz/findings/)"
    exit 1
  fi
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb|^Done" "build/fuzz/$target.log" || true
done
echo "fuzzing: no findings"
