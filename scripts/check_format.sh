#!/usr/bin/env bash
# Checks that every C++ file of the project follows .clang-format
# (clang-format 14, Debian's clang-format package). Lists the files that
# would change and exits 1; exits 0 when all are formatted.
# Usage: scripts/check_format.sh [--fix]   (--fix rewrites the files in place)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cd "$here"
fmt=$(command -v clang-format-14 || command -v clang-format || true)
if [ -z "$fmt" ]; then
  echo "check_format: clang-format is not installed (scripts/setup.sh installs it for the tests)" >&2
  exit 1
fi
# The project's sources: app, engine, tests, third_party glue.
mapfile -t files < <(find app engine tests third_party -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) \
  -not -path '*/node_modules/*' | sort)
if [ "${1:-}" = "--fix" ]; then
  "$fmt" -i "${files[@]}"
  exit 0
fi
# One clang-format run over every file; it names each file that would change.
rc=0
out=$("$fmt" --dry-run -Werror "${files[@]}" 2>&1) || rc=$?
mapfile -t bad < <(printf '%s\n' "$out" | sed -n 's/^\([^:]*\):[0-9]*:[0-9]*: error: code should be clang-formatted.*/\1/p' | sort -u)
if [ "$rc" != 0 ] && [ ${#bad[@]} = 0 ]; then
  printf '%s\n' "$out" | head -20 >&2
  echo "check_format: clang-format failed (exit $rc)" >&2
  exit 1
fi
if [ ${#bad[@]} -gt 0 ]; then
  echo "check_format: ${#bad[@]} of ${#files[@]} files do not follow .clang-format:" >&2
  printf '  %s\n' "${bad[@]}" >&2
  echo "check_format: run scripts/check_format.sh --fix" >&2
  exit 1
fi
echo "check_format: ${#files[@]} files follow .clang-format"
