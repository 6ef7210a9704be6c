#!/bin/sh
# Peach localization against a running daemon after examples/calibrate.sh activated a
# calibration: move the arm to the picking pose (the simulator's, or PICKING_POSE='[x, y, z, a,
# b, c]' in the robot's format), localize the peaches in view and download the overlay.
# Usage: examples/localize.sh [BASE_URL]   (default http://127.0.0.1:8080)
# Set HANDEYE_TOKEN when the daemon requires one. The last line printed is the /v1/localize
# response (one line of JSON); the overlay goes to ${OVERLAY:-peaches.png}.
set -eu
BASE=${1:-http://127.0.0.1:8080}
AUTH=""
[ -n "${HANDEYE_TOKEN:-}" ] && AUTH="Authorization: Bearer $HANDEYE_TOKEN"

fail() { echo "localize.sh: $*" >&2; exit 1; }
command -v jq >/dev/null || fail "needs jq (scripts/install-deps.sh installs it)"
# call METHOD PATH [BODY]: prints the body; fails on any non-2xx status with the problem document.
# Use it as `x=$(call ...)`, never inside a pipe: a pipe's status is that of its last command.
call() {
  out=$(curl -sS -X "$1" -H "Content-Type: application/json" ${AUTH:+-H "$AUTH"} \
    -w '\n%{http_code}' ${3:+--data "$3"} "$BASE$2") || fail "$1 $2: curl failed"
  code=$(printf '%s' "$out" | tail -n 1)
  body=$(printf '%s' "$out" | sed '$d')
  case "$code" in 2??) printf '%s' "$body" ;; *) fail "$1 $2 -> $code: $body" ;; esac
}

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
