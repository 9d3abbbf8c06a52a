#!/usr/bin/env bash
# scripts/spy under Xvfb: the real lcm-spy starts with our types and stays
# alive while a short real-time run (sim + native controller, 3 s) goes on
# its URL, and lcm-spy's own channel table (read by SpyProbe in a second spy)
# lists every channel of the run with its echorig type and no undecodable
# message. (Real time, not a replayed log: a log of a lockstep run holds
# thousands of messages within a fraction of a second.)
#
#   spy_test.sh SOURCE_DIR ECHORIG_SIM ECHORIG_CONTROLLER XVFB
set -euo pipefail
SRC=$1 SIM=$2 CONTROLLER=$3 XVFB=$4
TMP=$(mktemp -d "${TMPDIR:-/tmp}/echorig-spy.XXXXXX")
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  rm -rf "$TMP"
}
trap cleanup EXIT
fail() { echo "spy_test: $*" >&2; for f in "$TMP"/*.log "$TMP"/*.out; do [ -f "$f" ] && { echo "== $f"; tail -30 "$f"; }; done; exit 1; }
export HOME=$TMP XDG_CACHE_HOME=$TMP/cache
URL="udpm://239.255.76.67:$((33000 + $$ % 2000))?ttl=0&recv_buf_size=2097152"
# Waits (bounded) until file $1 holds a line matching $2.
await() { for _ in $(seq 600); do grep -q "$2" "$1" 2>/dev/null && return 0; sleep 0.1; done; return 1; }

"$XVFB" -displayfd 3 -nolisten tcp -screen 0 1280x1024x24 3>"$TMP/display" >"$TMP/xvfb.log" 2>&1 &
pids+=($!)
await "$TMP/display" '[0-9]' || fail "Xvfb did not start"
export DISPLAY=:$(head -1 "$TMP/display")

cp=$("$SRC/scripts/spy" --classpath) || fail "scripts/spy --classpath failed"
mkdir -p "$TMP/probe"
javac -nowarn -cp "$cp" -d "$TMP/probe" "$SRC/tests/spy/SpyProbe.java" || fail "javac SpyProbe failed"

"$SRC/scripts/spy" --lcm-url "$URL" >"$TMP/spy.log" 2>&1 &
spy=$!
pids+=("$spy")
channels=(SONAR=sonar_t COMPASS=compass_t ENCODERS=encoders_t WHEEL_CMD=wheel_cmd_t
          ROBOT_STATE=robot_state_t SIM_EVENT=sim_event_t CONTROLLER_STATUS=controller_status_t)
java -Djava.net.preferIPv4Stack=true -cp "$cp:$TMP/probe" SpyProbe "$URL" 60 "${channels[@]}" \
  >"$TMP/probe.out" 2>&1 &
probe=$!
pids+=("$probe")
await "$TMP/probe.out" '^READY' || fail "lcm-spy (probe) did not open its window"
await "$TMP/spy.log" 'Found [0-9]* LCM types' || fail "lcm-spy did not load our types"

"$CONTROLLER" --lcm-url "$URL" --quiet >"$TMP/controller.log" 2>&1 &
pids+=($!)
# A run publishes SIM_EVENT only at its start and end, and one datagram can be
# lost while two JVMs load on a busy machine: repeat short runs (bounded)
# until the probe has seen every channel.
for _ in 1 2 3 4 5; do
  "$SIM" --lcm-url "$URL" --mode realtime --duration 3 --quiet >"$TMP/sim.log" 2>&1 \
    || fail "echorig-sim failed"
  kill -0 "$probe" 2>/dev/null || break
done
wait "$probe" || fail "lcm-spy did not decode every channel"
kill -0 "$spy" 2>/dev/null || fail "scripts/spy died"
! grep -q 'Exception' "$TMP/spy.log" || fail "lcm-spy threw an exception"
ntypes=$(sed -n 's/.*Found \([0-9]*\) LCM types.*/\1/p' "$TMP/spy.log" | head -1)
nlcm=$(ls "$SRC"/lcm_types/*.lcm | wc -l)
[ "$ntypes" -ge "$nlcm" ] || fail "lcm-spy found $ntypes types, lcm_types/ has $nlcm"
grep '^ROW' "$TMP/probe.out"
echo "spy_test: ok ($ntypes types)"
