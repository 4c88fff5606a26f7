#!/usr/bin/env bash
# Runs every libFuzzer target of a build (configured with -DINTENTNAV_FUZZ_ENGINE=libfuzzer)
# for a bounded time each, one at a time, starting from the committed seeds and crash
# regressions. New inputs go to a temporary directory, never to fuzz/corpus.
#   fuzz/run_fuzzers.sh BUILD_DIR SECONDS_PER_TARGET [TARGET...]
# Prints executions, exec/s and coverage per target; exits non-zero on any crash, leak,
# timeout, OOM or sanitizer report, naming the input that triggered it (kept in
# $INTENTNAV_FUZZ_ARTIFACTS, default a temporary directory that is not deleted then).
set -u -o pipefail

if [[ $# -lt 2 ]]; then
  echo "usage: $0 BUILD_DIR SECONDS_PER_TARGET [TARGET...]" >&2
  exit 2
fi
build_dir=$1
seconds=$2
shift 2
if ! [[ $seconds =~ ^[0-9]+$ ]] || [[ $seconds -lt 1 ]]; then
  echo "$0: SECONDS_PER_TARGET must be a positive integer" >&2
  exit 2
fi
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
fuzz_bin_dir=$build_dir/fuzz
if [[ ! -d $fuzz_bin_dir ]]; then
  echo "$0: $fuzz_bin_dir does not exist (build the intentnav_fuzzers target first)" >&2
  exit 2
fi

targets=("$@")
if [[ ${#targets[@]} -eq 0 ]]; then
  for src in "$here"/fuzz_*.cpp; do
    name=$(basename "$src" .cpp)
    [[ -x $fuzz_bin_dir/$name ]] && targets+=("${name#fuzz_}")
  done
fi
if [[ ${#targets[@]} -eq 0 ]]; then
  echo "$0: no fuzz binaries in $fuzz_bin_dir" >&2
  exit 2
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/intentnav-fuzz.XXXXXX")
artifacts=${INTENTNAV_FUZZ_ARTIFACTS:-$work/artifacts}
mkdir -p "$artifacts"
keep_work=0
cleanup() { [[ $keep_work -eq 0 ]] && rm -rf "$work"; }
trap cleanup EXIT

# Sanitizer reports must end the run with a non-zero status, and leaks count.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

# One target: fuzzes, then writes its table row to $work/$t.row and, on failure, the
# details to $work/$t.report (printed after the table, in target order).
fuzz_one() {
  local t=$1 bin=$fuzz_bin_dir/fuzz_$1
  local row=$work/$t.row report=$work/$t.report log=$work/$t.log
  if [[ ! -x $bin ]]; then
    echo "$0: $bin is missing" >"$report"
    printf '%-20s %12s %10s %8s %8s  %s\n' "$t" - - - - "FAILED (missing)" >"$row"
    return
  fi
  local new_corpus=$work/corpus_$t
  mkdir -p "$new_corpus" "$artifacts/$t"
  local seeds=("$here/corpus/$t")
  [[ -d $here/regressions/$t ]] && seeds+=("$here/regressions/$t")
  local dict=()
  [[ -f $here/dict/$t.dict ]] && dict=("-dict=$here/dict/$t.dict")
  # The first directory receives new inputs; the committed ones are only read.
  "$bin" "$new_corpus" "${seeds[@]}" "${dict[@]}" \
    -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -max_len=16384 \
    -print_final_stats=1 -artifact_prefix="$artifacts/$t/" >"$log" 2>&1
  local rc=$?
  local execs rate cov ft crash result=ok
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  cov=$(grep -Eo 'cov: [0-9]+' "$log" | tail -1 | awk '{print $2}')
  ft=$(grep -Eo 'ft: [0-9]+' "$log" | tail -1 | awk '{print $2}')
  crash=$(ls -1 "$artifacts/$t" 2>/dev/null | head -1)
  if [[ $rc -ne 0 || -n $crash ]] || grep -qE 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:|SUMMARY: ' "$log"; then
    result="FAILED (rc $rc)"
    {
      echo "---- $t: last lines of $log"
      grep -E 'ERROR:|SUMMARY:|runtime error:|Test unit written to|==[0-9]+==' "$log" | head -20
      tail -n 30 "$log"
      for f in "$artifacts/$t"/*; do
        [[ -e $f ]] && echo "crashing input: $f"
      done
    } >"$report"
  fi
  printf '%-20s %12s %10s %8s %8s  %s\n' "$t" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" "$result" >"$row"
}

# Each libFuzzer process is single-threaded, so targets run side by side, one per core
# ($INTENTNAV_FUZZ_JOBS overrides): the same seconds of fuzzing per target in less wall time.
jobs=${INTENTNAV_FUZZ_JOBS:-$(nproc)}
if ! [[ $jobs =~ ^[0-9]+$ ]] || [[ $jobs -lt 1 ]]; then
  echo "$0: INTENTNAV_FUZZ_JOBS must be a positive integer" >&2
  exit 2
fi
running=0
for t in "${targets[@]}"; do
  if [[ $running -ge $jobs ]]; then
    wait -n
    running=$((running - 1))
  fi
  fuzz_one "$t" &
  running=$((running + 1))
done
wait

failed=()
printf '%-20s %12s %10s %8s %8s  %s\n' target executions exec/s cov ft result
for t in "${targets[@]}"; do
  if [[ -f $work/$t.row ]]; then
    cat "$work/$t.row"
  else
    printf '%-20s %12s %10s %8s %8s  %s\n' "$t" - - - - "FAILED (no result)"
  fi
  if [[ -f $work/$t.report || ! -f $work/$t.row ]]; then
    failed+=("$t")
    keep_work=1
  fi
done
for t in "${targets[@]}"; do
  [[ -f $work/$t.report ]] && cat "$work/$t.report" >&2
done

if [[ ${#failed[@]} -ne 0 ]]; then
  echo "fuzzing FAILED: ${failed[*]} (logs and inputs kept under $work, artifacts in $artifacts)" >&2
  exit 1
fi
echo "fuzzing passed: ${#targets[@]} targets, ${seconds}s each"
