#!/bin/bash
# The helper scripts a user runs by hand answer --help with their usage
# (exit 0) and a bad argument with one line and exit 2, never a traceback.
#   scripts_cli.sh SOURCE_DIR
set -uo pipefail
src=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

kinds=$src/scripts/sweep-failure-kinds
"$kinds" --help >"$tmp/out" 2>&1 || fail "sweep-failure-kinds --help: exit $?"
grep -q "^Usage: scripts/sweep-failure-kinds DIR" "$tmp/out" || fail "no usage: $(cat "$tmp/out")"
"$kinds" >"$tmp/out" 2>&1; rc=$?
[ $rc -eq 2 ] || fail "sweep-failure-kinds without DIR: exit $rc"
"$kinds" "$tmp/not-a-sweep" >"$tmp/out" 2>&1; rc=$?
[ $rc -eq 2 ] || fail "sweep-failure-kinds on a missing directory: exit $rc"
grep -q "not a sweep output directory" "$tmp/out" || fail "message: $(cat "$tmp/out")"
! grep -q Traceback "$tmp/out" || fail "a traceback: $(cat "$tmp/out")"

"$src/scripts/dev" --help >"$tmp/out" 2>&1 || fail "scripts/dev --help: exit $?"
grep -q "scripts/dev bench" "$tmp/out" || fail "scripts/dev --help: $(cat "$tmp/out")"
! grep -q "set -euo" "$tmp/out" || fail "scripts/dev --help shows its code: $(cat "$tmp/out")"
echo "ok"
