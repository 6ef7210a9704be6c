# Sourced by the example scripts: BASE (from $1, default http://127.0.0.1:8080), the bearer
# token from HANDEYE_TOKEN, fail MESSAGE, and call METHOD PATH [BODY], which prints the body and
# fails on any non-2xx status with the problem document. Set SCRIPT before sourcing.
BASE=${1:-http://127.0.0.1:8080}
AUTH=""
[ -n "${HANDEYE_TOKEN:-}" ] && AUTH="Authorization: Bearer $HANDEYE_TOKEN"

fail() { echo "$SCRIPT: $*" >&2; exit 1; }
command -v jq >/dev/null || fail "needs jq (scripts/install-deps.sh installs it)"
# Use it as `x=$(call ...)`, never inside a pipe: a pipe's status is that of its last command.
call() {
  out=$(curl -sS -X "$1" -H "Content-Type: application/json" ${AUTH:+-H "$AUTH"} \
    -w '\n%{http_code}' ${3:+--data "$3"} "$BASE$2") || fail "$1 $2: curl failed"
  code=$(printf '%s' "$out" | tail -n 1)
  body=$(printf '%s' "$out" | sed '$d')
  case "$code" in 2??) printf '%s' "$body" ;; *) fail "$1 $2 -> $code: $body" ;; esac
}
