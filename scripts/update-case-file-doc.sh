#!/usr/bin/env bash
# Regenerates the reference part of docs/case-file.md from the parameter table
# (libs/io/src/case_parameters.cpp). Run after adding or changing a case key:
#   bash scripts/update-case-file-doc.sh [build-dir]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
cmake --build "$build" --target test_case_file >/dev/null
# The docs test writes the current reference to <build>/case-file-reference.md when it differs.
(cd "$build/tests/unit" && ./test_case_file --gtest_filter='CaseFileDocs.*' >/dev/null) || true
ref="$build/case-file-reference.md"
[ -f "$ref" ] || { echo "docs/case-file.md is already current"; exit 0; }
python3 - "$root/docs/case-file.md" "$ref" <<'PY'
import sys
doc, ref = sys.argv[1], open(sys.argv[2]).read()
s = open(doc).read()
a = s.index("<!-- BEGIN GENERATED -->") + len("<!-- BEGIN GENERATED -->")
b = s.index("<!-- END GENERATED -->")
open(doc, "w").write(s[:a] + "\n" + ref + s[b:])  # exactly what the docs test compares
PY
rm -f "$ref"
echo "docs/case-file.md updated"
