#!/usr/bin/env bash
# The kerf demo: install what is missing, build, start a kerf-server on
# loopback with its own SQLite database, submit the reference scene with the kerf CLI and
# stream its progress, print the result, submit it again to show the cache answering at once,
# show the jobs through the web dashboard's API (the dashboard is open while it runs), and stop
# the server. After the build it takes well under two minutes (the reference scene
# is 0.1 ms of sawing).
set -euo pipefail
cd "$(dirname "$0")/.."

./deploy/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target kerf-server kerf kerf-sim
bin=build/release/bin

work=$(mktemp -d -t kerf-demo.XXXXXX)
server_pid=
cleanup() {
  if [[ -n $server_pid ]] && kill -0 "$server_pid" 2>/dev/null; then
    kill -TERM "$server_pid" && wait "$server_pid" || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT

echo "== starting kerf-server on loopback (database and run records in $work)"
"$bin/kerf-server" --listen 127.0.0.1:0 --db "$work/kerf.db" --data-dir "$work/data" --http 127.0.0.1:0 \
  >"$work/server.out" &
server_pid=$!
for _ in $(seq 100); do
  grep -q "listening on" "$work/server.out" 2>/dev/null && break
  sleep 0.1
done
cat "$work/server.out"
address=$(sed -n 's/.*listening on \([^,]*\),.*/\1/p' "$work/server.out")
[[ -n $address ]] || { echo "demo: kerf-server did not start" >&2; exit 1; }
dashboard=$(sed -n 's/.*dashboard \(http:[^ ]*\).*/\1/p' "$work/server.out")
echo "(the web dashboard follows the jobs at $dashboard while the demo runs)"

echo
echo "== kerf submit engine/scenes/reference.json --watch   (progress on stderr)"
"$bin/kerf" --server "$address" submit engine/scenes/reference.json --watch

echo
echo "== the same scene again: answered from the result cache"
time "$bin/kerf" --server "$address" submit engine/scenes/reference.json --json

echo
echo "== the lab's result database"
"$bin/kerf" --server "$address" query

echo
echo "== the dashboard's JSON API: GET ${dashboard}api/jobs"
/usr/bin/python3 -c '
import json, sys, urllib.request
for job in json.load(urllib.request.urlopen(sys.argv[1] + "api/jobs"))["jobs"]:
    print(job["job_id"], job["state"], "cached" if job["cached"] else "ran", job.get("progress", {}).get("steps", "0"), "steps")
' "$dashboard"

echo
echo "== stopping the server (SIGTERM: running jobs are checkpointed, the database closed)"
kill -TERM "$server_pid"
wait "$server_pid"
server_pid=
