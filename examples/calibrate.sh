#!/bin/sh
# The whole eye-in-hand calibration against a running daemon (`make run`), with curl and jq:
# create a calibration with the simulator's taught poses, start it (the daemon moves, captures
# and detects), follow the job's events, record the four corner touch points from the robot's
# TCP (in the simulator, bring the TCP onto each corner circle first), solve, activate.
# Usage: examples/calibrate.sh [BASE_URL]   (default http://127.0.0.1:8080)
# Set HANDEYE_TOKEN when the daemon requires one. The last line printed is the result document.
set -eu
SCRIPT=calibrate.sh
. "$(dirname "$0")/api.sh"

call GET /v1/health >/dev/null
truth=$(call GET /v1/sim/truth) || fail "the daemon has no simulated devices (/v1/sim/truth)"
create=$(printf '%s' "$truth" | jq -c '{name: "calibrate.sh", units: .robot_format.units,
  rotation: .robot_format.rotation, poses: .taught_poses}')
calibration=$(call POST /v1/calibrations "$create")
id=$(printf '%s' "$calibration" | jq -r .id)
echo "calibration $id" >&2

job=$(call POST "/v1/calibrations/$id/start")
job_id=$(printf '%s' "$job" | jq -r .id)
echo "job $job_id: following its events" >&2
curl -sS -N "$BASE/v1/jobs/$job_id/events" | grep '^event:\|^data:' >&2 || true
job=$(call GET "/v1/jobs/$job_id")
state=$(printf '%s' "$job" | jq -r .state)
[ "$state" = succeeded ] || fail "job $job_id ended $state"

for corner in upper_left upper_right lower_left lower_right; do
  call POST /v1/sim/touch "{\"corner\": \"$corner\"}" >/dev/null
  call POST "/v1/calibrations/$id/touch-points" "{\"corner\": \"$corner\", \"from\": \"robot\"}" >/dev/null
  echo "touch point $corner recorded" >&2
done

result=$(call POST "/v1/calibrations/$id/solve" '{"method": "robust"}')
call POST "/v1/calibrations/$id/activate" >/dev/null
echo "activated $id" >&2
printf '%s\n' "$result" | jq -c .
