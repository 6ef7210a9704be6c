#!/bin/sh
# Loopback load test of the daemon with wrk (Debian package `wrk`): GET /v1/health and
# POST /v1/solve with a problem of n = 40 correspondences (10 captures x 4 touch points, exact
# data, method svd). Starts its own daemon on a free port with a temporary data directory.
# Usage: bench/http_load.sh [BUILD_DIR] [SECONDS] [CONNECTIONS]
set -eu
BUILD=${1:-build}
SECONDS_=${2:-10}
CONNS=${3:-32}
command -v wrk >/dev/null || { echo "http_load.sh: wrk is not installed (apt-get install wrk)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'kill $pid 2>/dev/null; rm -rf "$tmp"' EXIT
cat > "$tmp/config.json" <<JSON
{"listen": "127.0.0.1:0", "data_dir": "$tmp/data", "log": {"level": "warn"}, "http": {"threads": 2}}
JSON
"$BUILD/server/handeye" serve --config "$tmp/config.json" --port-file "$tmp/port" 2>"$tmp/log" &
pid=$!
i=0; while [ ! -s "$tmp/port" ] && [ $i -lt 300 ]; do sleep 0.1; i=$((i+1)); done
port=$(cat "$tmp/port")

python3 - "$tmp/problem.json" <<'PY'
import json, math, sys
def mul(A, B): return [[sum(A[i][k]*B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
def apply(A, v): return [sum(A[i][k]*v[k] for k in range(3)) for i in range(3)]
def T(A): return [[A[j][i] for j in range(3)] for i in range(3)]
def rot(axis, a):
    c, s = math.cos(a), math.sin(a)
    if axis == 'x': return [[1,0,0],[0,c,-s],[0,s,c]]
    if axis == 'y': return [[c,0,s],[0,1,0],[-s,0,c]]
    return [[c,-s,0],[s,c,0],[0,0,1]]
cam_R = mul(mul(rot('z', 0.2), rot('y', -0.1)), rot('x', 0.15)); cam_t = [30.0, -45.0, 80.0]
base = [[600,-100,0],[600,100,0],[750,-100,0],[750,100,0]]
caps = []
for c in range(10):
    a, b, g = 0.25*math.sin(c*1.3), 0.25*math.cos(c*0.7), 0.4*math.sin(c*2.1)
    R = mul(mul(rot('z', g), rot('y', math.pi + b)), rot('x', a))
    t = [650 + 6*c, 10*c - 20, 550 + 7*c]
    pts = []
    for i, p in enumerate(base):
        p_end = apply(T(R), [p[k] - t[k] for k in range(3)])
        p_cam = apply(T(cam_R), [p_end[k] - cam_t[k] for k in range(3)])
        pts.append({"index": i, "camera": p_cam})
    deg = 180 / math.pi
    caps.append({"id": "c%d" % c, "pose": [t[0], t[1], t[2], a*deg, (math.pi + b)*deg, g*deg], "points": pts})
doc = {"units": {"length": "mm", "angle": "deg"}, "rotation": "Rz*Ry*Rx",
       "touch_points": [{"index": i, "base": p} for i, p in enumerate(base)],
       "captures": caps, "solver": {"method": "svd", "check_conventions": False}}
json.dump(doc, open(sys.argv[1], "w"))
PY
code=$(curl -s -o "$tmp/result.json" -w '%{http_code}' -H 'Content-Type: application/json' --data @"$tmp/problem.json" "http://127.0.0.1:$port/v1/solve")
[ "$code" = 200 ] || { echo "http_load.sh: POST /v1/solve gave $code: $(cat "$tmp/result.json")" >&2; exit 1; }

cat > "$tmp/solve.lua" <<LUA
local f = io.open("$tmp/problem.json", "r")
wrk.method = "POST"
wrk.body = f:read("*a")
f:close()
wrk.headers["Content-Type"] = "application/json"
LUA
# CPU seconds (user + system) of a process, from /proc: the server's CPU per request tells what
# the machine could serve when it is not shared (wall-clock throughput depends on the load).
cpu_ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }
hz=$(getconf CLK_TCK)
run() {  # run NAME wrk-arguments...
  name=$1; shift
  echo "== $name ($CONNS connections, ${SECONDS_}s; load: $(cut -d' ' -f1-3 /proc/loadavg))"
  before=$(cpu_ticks "$pid")
  wrk -t2 -c"$CONNS" -d"${SECONDS_}s" --latency "$@" | tee "$tmp/wrk.txt"
  after=$(cpu_ticks "$pid")
  requests=$(awk '/requests in/ {print $1}' "$tmp/wrk.txt")
  awk -v t=$((after - before)) -v hz="$hz" -v n="$requests" -v s="$SECONDS_" 'BEGIN {
    printf "server CPU: %.1f us per request, %.2f cores busy\n", t / hz * 1e6 / n, t / hz / s }'
}
run "GET /v1/health" "http://127.0.0.1:$port/v1/health"
run "POST /v1/solve, n = 40" -s "$tmp/solve.lua" "http://127.0.0.1:$port/v1/solve"
