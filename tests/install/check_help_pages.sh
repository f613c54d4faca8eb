#!/bin/sh
# The installed man page and bash completion: PREFIX. Both come from `ptv --help`,
# so they must name every command, and the completion must complete them.
set -eu
prefix=$1
man=$prefix/share/man/man1/ptv.1
comp=$prefix/share/bash-completion/completions/ptv
for f in "$man" "$comp"; do [ -s "$f" ] || { echo "not installed: $f"; exit 1; }; done
head -1 "$man" | grep -q '^\.TH PTV 1 '
for c in $("$prefix/bin/ptv" --help | sed -n '/^[Ss][Uu][Bb][Cc][Oo][Mm][Mm][Aa][Nn][Dd][Ss]:/,$p' | awk 'NR > 1 && /^  [a-z]/ {print $1}'); do
  grep -q "^\.SS \"ptv $c\"" "$man" || { echo "ptv.1 lacks ptv $c"; exit 1; }
done
# groff reads it without a warning (when groff is there)
if command -v groff > /dev/null; then
  warnings=$(groff -man -Tutf8 -ww "$man" 2>&1 > /dev/null)
  [ -z "$warnings" ] || { echo "groff: $warnings"; exit 1; }
fi
got=$(bash -c ". '$comp'; COMP_WORDS=(ptv trac); COMP_CWORD=1; _ptv; echo \${COMPREPLY[*]}")
test "$got" = "track" || { echo "completion of 'ptv trac': '$got'"; exit 1; }
got=$(bash -c ". '$comp'; COMP_WORDS=(ptv export --constant); COMP_CWORD=2; _ptv; echo \${COMPREPLY[*]}")
test "$got" = "--constant-count" || { echo "completion of 'ptv export --constant': '$got'"; exit 1; }
echo "ptv.1 and bash completion installed"
