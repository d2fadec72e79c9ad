#!/usr/bin/env bash
# Build every fuzz target in fuzz/ on the stable toolchain and run each for SECONDS (default 60).
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]      (SECONDS = 0: build only)
#
# No cargo-fuzz install is needed: the targets are built with plain `cargo build` and the
# instrumentation flags cargo-fuzz itself passes (SanitizerCoverage through `-Cpasses=sancov-module`
# and LLVM arguments, all stable), into the same directory `cargo fuzz build` uses
# (fuzz/target/<triple>/release), with the corpus in fuzz/corpus/<target> and crashes in
# fuzz/artifacts/<target>, so `cargo fuzz run <target>` works on the same tree where cargo-fuzz is
# installed. FUZZ_ASAN=1 adds AddressSanitizer, which needs `-Zsanitizer` and so
# RUSTC_BOOTSTRAP=1 on stable (the library is safe Rust; ASan only matters for the dependencies'
# unsafe code). FUZZ_JOBS=N runs N targets at a time (default 1). FUZZ_NICE sets the niceness
# (default 10). FUZZ_SEED=N fixes libFuzzer's random seed (CI does, so its smoke repeats the same
# mutations run after run). Exits non-zero if any target finds a crash, a timeout or a leak.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
jobs="${FUZZ_JOBS:-1}"
niceness="${FUZZ_NICE:-10}"
triple="$(rustc -vV | sed -n 's/^host: //p')"

flags=(
  -Cpasses=sancov-module
  -Cllvm-args=-sanitizer-coverage-level=4
  -Cllvm-args=-sanitizer-coverage-inline-8bit-counters
  -Cllvm-args=-sanitizer-coverage-pc-table
  -Cllvm-args=-sanitizer-coverage-trace-compares
  -Cllvm-args=-sanitizer-coverage-stack-depth
  -Cllvm-args=-simplifycfg-branch-fold-threshold=0
  --cfg fuzzing
  -Cdebug-assertions
  -Coverflow-checks
)
if [[ "${FUZZ_ASAN:-0}" == 1 ]]; then
  export RUSTC_BOOTSTRAP=1
  flags+=(-Zsanitizer=address)
fi
# --target keeps the flags off build scripts and proc macros (serde_derive, thiserror), as cargo-fuzz does.
export RUSTFLAGS="${flags[*]}"
export CARGO_INCREMENTAL=0
echo "== fuzz build ($triple)"
nice -n "$niceness" cargo build --manifest-path fuzz/Cargo.toml --release --locked \
  --target "$triple" --target-dir fuzz/target --bins

if [[ "$seconds" == 0 ]]; then exit 0; fi  # `scripts/fuzz.sh 0`: build only

all=()
for f in fuzz/fuzz_targets/*.rs; do all+=("$(basename "$f" .rs)"); done
if (( $# > 0 )); then targets=("$@"); else targets=("${all[@]}"); fi
bin="fuzz/target/$triple/release"
log="fuzz/target/logs"
mkdir -p "$log"

run_one() {
  local t="$1"
  mkdir -p "fuzz/corpus/$t" "fuzz/artifacts/$t"
  local seeds=() extra=()
  [[ -d "fuzz/seeds/$t" ]] && seeds=("fuzz/seeds/$t")
  [[ -n "${FUZZ_SEED:-}" ]] && extra=(-seed="$FUZZ_SEED")
  # Files are small, numeric inputs smaller; the skill and problem seeds are ~4 KB.
  local max_len=4096
  case "$t" in skill_json|problem_json|urdf) max_len=16384 ;; esac
  # -timeout: one input taking over 10 s is a hang; -rss_limit_mb: a runaway allocation is a bug.
  if nice -n "$niceness" "$bin/$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -max_len="$max_len" -print_final_stats=1 -artifact_prefix="fuzz/artifacts/$t/" "${extra[@]}" \
      "fuzz/corpus/$t" "${seeds[@]}" >"$log/$t.log" 2>&1; then
    echo "ok    $t: $(grep -E '^#[0-9]+.*(DONE|pulse|NEW|REDUCE)' "$log/$t.log" | tail -1)"
  else
    echo "FAIL  $t (log: $log/$t.log, artifacts: fuzz/artifacts/$t/)"
    tail -40 "$log/$t.log"
    return 1
  fi
}

echo "== fuzz run: ${#targets[@]} targets, ${seconds} s each, $jobs at a time"
status=0
running=0
pids=()
for t in "${targets[@]}"; do
  run_one "$t" & pids+=($!)
  running=$((running + 1))
  if (( running >= jobs )); then
    wait "${pids[0]}" || status=1
    pids=("${pids[@]:1}")
    running=$((running - 1))
  fi
done
for p in "${pids[@]}"; do wait "$p" || status=1; done
exit "$status"
