#!/bin/sh
# The whole eye-in-hand calibration against a running daemon (`make run`), with curl only:
# create a calibration with the simulator's taught poses, start it (the daemon moves, captures
# and detects), follow the job's events, record the four corner touch points from the robot's
# TCP (in the simulator, bring the TCP onto each corner circle first), solve, activate.
# Usage: examples/calibrate.sh [BASE_URL]   (default http://127.0.0.1:8080)
# Set HANDEYE_TOKEN when the daemon requires one. The last line printed is the result document.
set -eu
BASE=${1:-http://127.0.0.1:8080}
AUTH=""
[ -n "${HANDEYE_TOKEN:-}" ] && AUTH="Authorization: Bearer $HANDEYE_TOKEN"

fail() { echo "calibrate.sh: $*" >&2; exit 1; }
# call METHOD PATH [BODY]: prints the body; fails on any non-2xx status with the problem document.
call() {
  out=$(curl -sS -X "$1" -H "Content-Type: application/json" ${AUTH:+-H "$AUTH"} \
    -w '\n%{http_code}' ${3:+--data "$3"} "$BASE$2") || fail "$1 $2: curl failed"
  code=$(printf '%s' "$out" | tail -n 1)
  body=$(printf '%s' "$out" | sed '$d')
  case "$code" in 2??) printf '%s' "$body" ;; *) fail "$1 $2 -> $code: $body" ;; esac
}
pick() { python3 -c "import json,sys; v=eval('json.load(sys.stdin)'+sys.argv[1]); print(v if isinstance(v, str) else json.dumps(v))" "$1"; }

call GET /v1/health >/dev/null
truth=$(call GET /v1/sim/truth) || fail "the daemon has no simulated devices (/v1/sim/truth)"
units=$(printf '%s' "$truth" | pick "['robot_format']['units']")
rotation=$(printf '%s' "$truth" | pick "['robot_format']['rotation']")
poses=$(printf '%s' "$truth" | pick "['taught_poses']")

calibration=$(call POST /v1/calibrations \
  "{\"name\": \"calibrate.sh\", \"units\": $units, \"rotation\": \"$rotation\", \"poses\": $poses}")
id=$(printf '%s' "$calibration" | pick "['id']")
echo "calibration $id" >&2

job=$(call POST "/v1/calibrations/$id/start")
job_id=$(printf '%s' "$job" | pick "['id']")
echo "job $job_id: following its events" >&2
curl -sS -N "$BASE/v1/jobs/$job_id/events" | grep '^event:\|^data:' >&2 || true
state=$(call GET "/v1/jobs/$job_id" | pick "['state']")
[ "$state" = succeeded ] || fail "job $job_id ended $state"

for corner in upper_left upper_right lower_left lower_right; do
  call POST /v1/sim/touch "{\"corner\": \"$corner\"}" >/dev/null
  call POST "/v1/calibrations/$id/touch-points" "{\"corner\": \"$corner\", \"from\": \"robot\"}" >/dev/null
  echo "touch point $corner recorded" >&2
done

result=$(call POST "/v1/calibrations/$id/solve" '{"method": "robust"}')
call POST "/v1/calibrations/$id/activate" >/dev/null
echo "activated $id" >&2
printf '%s\n' "$result" | python3 -c "import json,sys; print(json.dumps(json.load(sys.stdin), separators=(',', ':')))"
