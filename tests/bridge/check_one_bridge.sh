#!/bin/sh
# Only the bridge (src/bridge/, include/echorig/bridge/) may include lcm-gen
# headers or spell a channel name; everything else uses the bridge's structs
# and its kChannel* constants. Prints each offending line and fails.
# Usage: check_one_bridge.sh SOURCE_DIR
cd "$1" || exit 2
types='echorig/[a-z0-9_]*_t\.hpp|echorig_[a-z0-9_]*_t\.h'
channels='"(SONAR|COMPASS|ENCODERS|MISSION|WHEEL_CMD|ROBOT_STATE|SIM_EVENT|CONTROLLER_STATUS|HIL_BOOT|HIL_STATUS|HIL_ERROR|HIL_STATS|AVR_PINS)"'
bad=$(grep -rnE "$types|$channels" src hil include tools \
        --include='*.c' --include='*.h' --include='*.cpp' --include='*.hpp' |
      grep -v '^src/bridge/' | grep -v '^include/echorig/bridge/')
if [ -n "$bad" ]; then
  echo "lcm-gen types or channel names outside the bridge:"
  echo "$bad"
  exit 1
fi
echo "one bridge: no lcm-gen type or channel name outside src/bridge and include/echorig/bridge"
