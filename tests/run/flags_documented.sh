#!/bin/bash
# Every flag a program's --help lists is documented in its README(s): a flag
# added to the code but not to the docs fails here.
#   flags_documented.sh SOURCE_DIR 'PROGRAM [SUBCOMMAND]' DOC[,DOC...] ...
set -uo pipefail
src=$1
shift
bad=0
while [ $# -ge 2 ]; do
  prog=$1 docs=$2
  shift 2
  files=()
  IFS=, read -ra names <<<"$docs"
  for d in "${names[@]}"; do files+=("$src/$d"); done
  # shellcheck disable=SC2086  # PROGRAM may carry its subcommand
  help=$($prog --help 2>&1) || { echo "FAIL: $prog --help: exit $?"; bad=1; continue; }
  for flag in $(grep -o -- '--[a-z][a-z-]*' <<<"$help" | sort -u); do
    [ "$flag" = "--help" ] && continue
    if ! grep -q -- "$flag\\b" "${files[@]}"; then
      echo "FAIL: $prog: $flag is not documented in $docs"
      bad=1
    fi
  done
done
[ $bad -eq 0 ] && echo "ok"
exit $bad
