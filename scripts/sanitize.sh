#!/usr/bin/env bash
# The test suite under the sanitizers (CI runs this after the normal suite):
#   build-asan: everything with AddressSanitizer + UndefinedBehaviorSanitizer
#               (LeakSanitizer included), the whole suite;
#   build-tsan: ThreadSanitizer, the capture tier (capture threads, the take
#               writer thread, the recorder).
# Usage: scripts/sanitize.sh [asan|tsan|all] (default all). JOBS=N sets the
# build and test parallelism (default: the number of cores).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
what=${1:-all}
jobs=${JOBS:-$(nproc)}
bash "$here/scripts/setup.sh"

# Leaks inside Mesa's OSMesa are not ours: tests/sanitizers/lsan.supp explains
# each suppression. UBSan and TSan findings stop the program (the test fails).
# intercept_tls_get_addr=0: GCC 12's sanitizer runtime tells a dynamic TLS
# block of a dlopen'ed library (Mesa's) from glibc's by its address modulo
# 4096, which some address layouts fool; LeakSanitizer then scans a range
# that is not memory and its tracer dies ("Tracer caught signal 11", exit 1
# with no report: `rosemotion render` about one run in two here, 2026-12-24).
# Without the interceptor the dynamic TLS of those libraries is not a root
# of the leak scan; the static TLS, stacks and globals of our code still are
# (google/sanitizers issue 1322; docs/reliability.md section 4).
export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1:intercept_tls_get_addr=0"
export LSAN_OPTIONS="suppressions=$here/tests/sanitizers/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$here/tests/sanitizers/tsan.supp"

stamp() { date -u +%H:%M:%S; }
t0=$(date +%s)

if [ "$what" = all ] || [ "$what" = asan ]; then
  echo "sanitize: $(stamp) configure build-asan (address,undefined)"
  cmake -S "$here" -B "$here/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DROSEMOTION_SANITIZE=address,undefined >/dev/null
  cmake --build "$here/build-asan" -j"$jobs"
  echo "sanitize: $(stamp) the whole suite under ASan+UBSan"
  (cd "$here/build-asan" && ctest --output-on-failure -j"$jobs")
  echo "sanitize: $(stamp) ASan+UBSan done after $(( $(date +%s) - t0 )) s"
fi

if [ "$what" = all ] || [ "$what" = tsan ]; then
  echo "sanitize: $(stamp) configure build-tsan (thread)"
  cmake -S "$here" -B "$here/build-tsan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DROSEMOTION_SANITIZE=thread >/dev/null
  cmake --build "$here/build-tsan" -j"$jobs" --target rosemotion test_capture
  echo "sanitize: $(stamp) the capture tier under TSan"
  # Linux 6.x randomises mmap more than GCC 12's TSan expects ("unexpected
  # memory mapping"): run without address-space randomisation when allowed.
  norand=""
  if setarch "$(uname -m)" -R true 2>/dev/null; then norand="setarch $(uname -m) -R"; fi
  # -L: by label, so this holds whether the tier is one ctest entry or one per test case.
  (cd "$here/build-tsan" && $norand ctest --output-on-failure -j"$jobs" -L '^capture$')
fi
echo "sanitize: $(stamp) done in $(( $(date +%s) - t0 )) s"
