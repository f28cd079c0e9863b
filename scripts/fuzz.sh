#!/usr/bin/env bash
# Builds the libFuzzer harnesses (tests/fuzz, clang + ASan + UBSan) into
# build-fuzz and runs each for SECONDS (default 60), one job each at nice 19,
# seeded with the real files of tests/data. Every crash, leak, time-out or
# out-of-memory input the fuzzers find is copied to tests/data/fuzz/NAME/,
# which the normal suite replays (tests/io_fuzz_replay.cpp); the working
# corpus grows in build-fuzz/corpus/NAME (kept between runs).
# Usage: scripts/fuzz.sh [SECONDS] [NAME...]   Prints executions per harness.
# JOBS=N: build parallelism (default 2); FUZZ_NO_BUILD=1: skip the build;
# FUZZ_NICE=N: the fuzzers' niceness (default 19: builds on the machine keep
# priority); FUZZ_TIMEOUT=S: seconds one input may take (default 60: at nice 19
# on a busy machine a fuzzer can wait seconds for a core, libFuzzer times wall clock);
# FUZZ_MAX_LEN=B: the largest input the fuzzers make (default 65536; 4096 runs
# several times more executions per second on the same seeds, cut to that size);
# FUZZ_RUNS=N: stop a harness after N executions (SECONDS stays the time limit).
# Exit status: 0 when nothing new was found, 1 otherwise.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
shift || true
all=(bvh leap_json lzstring take take_repaired anyscript anybody_log anybody_output edit_file)
names=("$@")
[ ${#names[@]} -eq 0 ] && names=("${all[@]}")
build="$here/build-fuzz"
command -v clang++ >/dev/null || ROSEMOTION_SETUP_FUZZ=1 bash "$here/scripts/setup.sh"
command -v clang++ >/dev/null || { echo "fuzz: clang++ is needed (Debian package clang)"; exit 2; }

if [ "${FUZZ_NO_BUILD:-0}" != 1 ]; then   # FUZZ_NO_BUILD=1: run what build-fuzz holds
  CXX=clang++ CC=clang cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DROSEMOTION_FUZZ=ON \
    -DROSEMOTION_BUILD_TESTS=OFF >/dev/null
  targets=()
  for n in "${names[@]}"; do targets+=("fuzz_$n"); done
  nice -n 10 cmake --build "$build" -j"${JOBS:-2}" --target "${targets[@]}"
fi

seeds_of() {
  case "$1" in
    bvh) echo "$here/tests/data/corpus/bvh" ;;
    leap_json) echo "$here/tests/data/corpus/leap/pinch-57fps.json" ;;
    lzstring) echo "$here/tests/data/corpus/leap/wave.json.lz" ;;
    take|take_repaired) echo "$here/tests/data/fuzz-seeds/take $here/tests/data/reliability" ;;
    anyscript) echo "$here/tests/data/corpus/anyscript $here/tests/data/corpus/anybody/output-model.any" ;;
    anybody_log) echo "$here/tests/data/corpus/anybody/anybodycon_output.txt" ;;
    anybody_output) echo "$here/tests/data/corpus/anybody/any_output_file.txt" ;;
    edit_file) echo "$here/tests/data/fuzz-seeds/edit_file" ;;
  esac
}

# With the kernel's autogroup scheduling (sched_autogroup_enabled) a nice
# value only ranks threads within their session's group: a fuzz run started
# from its own session (setsid, a new terminal) would otherwise take as much
# CPU as all the builds of another session together. The group's own nice
# value ranks the groups.
if [ -w /proc/self/autogroup ]; then echo "${FUZZ_NICE:-19}" >/proc/self/autogroup 2>/dev/null || true; fi

export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
new=0
printf '%-16s %14s %10s %8s %s\n' harness executions exec/s corpus findings
for n in "${names[@]}"; do
  corpus="$build/corpus/$n"
  found="$build/found/$n"
  mkdir -p "$corpus" "$found"
  for s in $(seeds_of "$n"); do
    if [ -d "$s" ]; then
      find "$s" -maxdepth 1 -type f ! -name README.md -exec cp -n {} "$corpus/" \;
    elif [ -f "$s" ]; then
      cp -n "$s" "$corpus/"
    fi
  done
  log="$build/fuzz-$n.log"
  # -max_len: real seeds are larger than libFuzzer's default 4 KiB; mutated
  # inputs stay below 64 KiB so that executions stay fast.
  runs=()
  [ -n "${FUZZ_RUNS:-}" ] && runs=(-runs="$FUZZ_RUNS")
  nice -n "${FUZZ_NICE:-19}" "$build/tests/fuzz/fuzz_$n" "$corpus" -max_total_time="$seconds" -max_len="${FUZZ_MAX_LEN:-65536}" \
    "${runs[@]}" -timeout="${FUZZ_TIMEOUT:-60}" \
    -rss_limit_mb=2048 -artifact_prefix="$found/" -print_final_stats=1 -close_fd_mask=3 >"$log" 2>&1 || true
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n1)
  findings=0
  for f in "$found"/*; do
    [ -f "$f" ] || continue
    dest="$here/tests/data/fuzz/$n"
    mkdir -p "$dest"
    sum=$(sha1sum "$f" | cut -c1-16)
    kind=$(basename "$f" | cut -d- -f1)
    if [ ! -f "$dest/$kind-$sum" ]; then
      cp "$f" "$dest/$kind-$sum"
      echo "fuzz: $n: new $kind input -> tests/data/fuzz/$n/$kind-$sum (log: $log)"
      new=1
    fi
    rm -f "$f"
    findings=$((findings + 1))
  done
  files=$(find "$corpus" -type f | wc -l)
  kib=$(du -sk "$corpus" | cut -f1)
  printf '%-16s %14s %10s %8s %s\n' "$n" "${execs:-?}" "${rate:-?}" "$files" "$findings"
  echo "$(date -u +%FT%TZ) $n seconds=$seconds max_len=${FUZZ_MAX_LEN:-65536} executions=${execs:-?} exec_per_s=${rate:-?} corpus_files=$files" \
    "corpus_kib=$kib findings=$findings" >>"$build/fuzz-history.txt"
done
exit $new
