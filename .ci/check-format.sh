#!/usr/bin/env bash
# Fails when a tracked C/C++ file does not follow .clang-format. The version is pinned to the
# one .clang-format names (Debian bookworm's clang-format-14, installed by install-deps.sh):
# other versions format some constructs differently.
set -euo pipefail
cd "$(dirname "$0")/.."
CLANG_FORMAT=${CLANG_FORMAT:-clang-format-14}
if ! command -v "$CLANG_FORMAT" >/dev/null 2>&1; then
  echo "check-format: $CLANG_FORMAT not found (bash .ci/install-deps.sh installs it)" >&2
  exit 2
fi
bad=()
while IFS= read -r -d '' f; do
  if ! "$CLANG_FORMAT" --dry-run --Werror "$f" >/dev/null 2>&1; then bad+=("$f"); fi
done < <(git ls-files -z -- '*.cpp' '*.hpp' '*.h' '*.c')
if ((${#bad[@]} > 0)); then
  echo "check-format: ${#bad[@]} file(s) do not follow .clang-format ($CLANG_FORMAT -i FILE):" >&2
  printf '  %s\n' "${bad[@]}" >&2
  exit 1
fi
echo "check-format: every tracked C/C++ file follows .clang-format"
