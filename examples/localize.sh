#!/bin/sh
# Peach localization against a running daemon after examples/calibrate.sh activated a
# calibration: move the arm to the picking pose (the simulator's, or PICKING_POSE='[x, y, z, a,
# b, c]' in the robot's format), localize the peaches in view and download the overlay.
# Usage: examples/localize.sh [BASE_URL]   (default http://127.0.0.1:8080)
# Set HANDEYE_TOKEN when the daemon requires one. The last line printed is the /v1/localize
# response (one line of JSON); the overlay goes to ${OVERLAY:-peaches.png}.
set -eu
SCRIPT=localize.sh
. "$(dirname "$0")/api.sh"

curl -sSf -o /dev/null "$BASE/v1/active" 2>/dev/null ||
  fail "no active calibration at $BASE: run examples/calibrate.sh first"
pose=${PICKING_POSE:-}
if [ -z "$pose" ]; then
  truth=$(call GET /v1/sim/truth) || fail "set PICKING_POSE: the daemon has no simulator to ask"
  pose=$(printf '%s' "$truth" | jq -c .picking_pose)
fi
call POST /v1/devices/robot/connect >/dev/null
call POST /v1/robot/move "{\"pose\": $pose}" >/dev/null
echo "at the picking pose $pose" >&2

response=$(call POST /v1/localize)
overlay=$(printf '%s' "$response" | jq -r .files.overlay)
curl -sS -f -o "${OVERLAY:-peaches.png}" "$BASE$overlay" || fail "GET $overlay failed"
printf '%s' "$response" | jq -r '.peaches[] | "peach \(.id): centre \(.center_base) radius \(.radius) score \(.score) \(.flags)"' >&2
printf '%s\n' "$response" | jq -c .
