#!/bin/sh
# Functions longer than N lines (default 80) in libptv/ (or the folders given
# after N), longest first: "lines file:line name". Lambdas are not listed on
# their own (they count in the function that holds them). Uses Universal
# Ctags (Debian: universal-ctags), its start and end line of each function.
#   scripts/long-functions.sh            # libptv, over 80 lines
#   scripts/long-functions.sh 60 apps libptv
set -eu
limit=${1:-80}
[ $# -gt 0 ] && shift
cd "$(dirname "$0")/.."
[ $# -eq 0 ] && set -- libptv
if ! ctags --version 2>/dev/null | grep -q Universal; then
  echo "long-functions.sh: Universal Ctags is needed (apt-get install universal-ctags)" >&2
  exit 2
fi
find "$@" -name '*.cpp' -o -name '*.hpp' | sort |
  ctags -L - --languages=C++ --c++-kinds=f --fields=+ne --sort=no -f - |
  awk -F'\t' -v limit="$limit" '
    $1 ~ /^__anon/ { next }  # lambdas
    {
      line = ""; end = "";
      for (i = 4; i <= NF; ++i) {
        if ($i ~ /^line:/) line = substr($i, 6);
        if ($i ~ /^end:/) end = substr($i, 5);
      }
      if (line != "" && end != "" && end - line + 1 > limit) printf "%d %s:%s %s\n", end - line + 1, $2, line, $1;
    }' |
  sort -rn
