#!/bin/bash
# echorig-view on a run directory it cannot use: exit 2 and a message that
# says what is wrong with RUN_DIR/trajectory.csv.
#   bad_run_dir.sh ECHORIG_VIEW
set -uo pipefail
view=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
expect() {  # DIR MESSAGE
  "$view" "$1" >"$tmp/out" 2>&1; rc=$?
  [ $rc -eq 2 ] || fail "$1: exit $rc: $(cat "$tmp/out")"
  grep -q "$2" "$tmp/out" || fail "$1: expected '$2': $(cat "$tmp/out")"
}
expect "$tmp/missing" "trajectory.csv: no such file"
mkdir -p "$tmp/dir/trajectory.csv"
expect "$tmp/dir" "trajectory.csv: not a regular file"
mkdir -p "$tmp/fifo" && mkfifo "$tmp/fifo/trajectory.csv"
expect "$tmp/fifo" "trajectory.csv: not a regular file"
mkdir -p "$tmp/empty" && : >"$tmp/empty/trajectory.csv"
expect "$tmp/empty" "trajectory.csv is empty"
echo ok
