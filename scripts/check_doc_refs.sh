#!/usr/bin/env bash
# Checks that every docs page (docs/*.md) the code, scripts and README cite is a
# file of the repository's docs/ (the shared background docs are not).
# Exits 1 listing the missing ones.
set -euo pipefail
cd "$(dirname "$0")/.."
missing=0
while read -r f; do
  if [ ! -f "$f" ]; then
    echo "check_doc_refs: $f is cited but not in the repository:" >&2
    grep -rln --include='*.cpp' --include='*.hpp' --include='*.sh' --include='*.py' --include='*.txt' "$f" \
      app engine tests scripts CMakeLists.txt 2>/dev/null | sed 's/^/  /' >&2 || true
    missing=$((missing + 1))
  fi
done < <(grep -rhoE 'docs/[A-Za-z0-9_.-]+\.md' app engine tests scripts shaders third_party CMakeLists.txt README.md \
           --exclude-dir=node_modules 2>/dev/null | sort -u)
[ "$missing" = 0 ] && echo "check_doc_refs: every cited docs/*.md exists" || exit 1
