#!/usr/bin/env bash
# The umbrella header includes every public header (issue 12: it once left out scene, pack, fem
# and io), and the README's library snippet is the install test's consumer, verbatim.
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
missing=()
for h in $(cd "$here/include" && find blastgran -mindepth 2 -name '*.hpp' | sort); do
  grep -q "^#include <$h>" "$here/include/blastgran/blastgran.hpp" || missing+=("$h")
done
[ ${#missing[@]} -eq 0 ] || { echo "umbrella: blastgran.hpp lacks ${missing[*]}" >&2; exit 1; }
/usr/bin/python3 - "$here/README.md" "$here/tests/install/consumer/main.cpp" <<'PY'
import re, sys
readme = open(sys.argv[1]).read()
section = readme.split("## Using it from another CMake project", 1)[1].split("\n## ", 1)[0]
blocks = re.findall(r"```cpp\n(.*?)```", section, re.S)
consumer = open(sys.argv[2]).read()
assert blocks, "README: no C++ snippet under 'Using it from another CMake project'"
assert blocks[0].strip() == consumer.strip(), "README's C++ snippet differs from tests/install/consumer/main.cpp"
PY
echo "umbrella: ok"
