#!/usr/bin/env bash
# SIGTERM / SIGINT during a long packing: the packer's progress callback notices the signal, the
# packing stops within a few seconds with one line on stderr and exit 143 / 130, and no result
# (packing.csv, summary.json) is left. A second signal ends the program at once.
set -uo pipefail
exe="$1"; out="$2"
rm -rf "$out"; mkdir -p "$out"
# The full ring of C-12-220-0.84 packs for about 90 s: long enough to signal.
slow=(pack --system C-12-220-0.84 --seed 1)

fail() { echo "signal_pack: $*" >&2; exit 1; }

# signal, expected exit code, case name
expect_stop() {
  local signal="$1" code="$2" name="$3" dir="$out/$3"
  "$exe" "${slow[@]}" --out "$dir" > "$out/$name.stdout" 2> "$out/$name.stderr" < /dev/null &
  local pid=$!
  sleep 2
  kill "-$signal" "$pid"
  local start=$SECONDS
  for _ in $(seq 1 100); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
  kill -0 "$pid" 2> /dev/null && { kill -KILL "$pid"; fail "$name: still packing 10 s after SIG$signal"; }
  wait "$pid"; local rc=$?
  [ "$rc" -eq "$code" ] || fail "$name: exit $rc, expected $code; stderr: $(cat "$out/$name.stderr")"
  [ "$(grep -c . "$out/$name.stderr")" -eq 1 ] || fail "$name: expected one line on stderr: $(cat "$out/$name.stderr")"
  grep -qE "^pack: interrupted by SIG$signal at relaxation step [0-9]+ \(phi 0\.[0-9]+ of 0\.84, [0-9.]+ s\); nothing written$" \
    "$out/$name.stderr" || fail "$name: unexpected message: $(cat "$out/$name.stderr")"
  [ ! -e "$dir/packing.csv" ] && [ ! -e "$dir/summary.json" ] || fail "$name: left a result in $dir"
  echo "signal_pack: $name: exit $rc after $((SECONDS - start)) s: $(cat "$out/$name.stderr")"
}

expect_stop TERM 143 term
expect_stop INT 130 int

# Two signals: the first asks the packing to stop, the second (default action restored) ends it.
"$exe" "${slow[@]}" --out "$out/twice" > /dev/null 2> "$out/twice.stderr" < /dev/null &
pid=$!
sleep 2
kill -INT "$pid"; kill -INT "$pid"
wait "$pid"; rc=$?
[ "$rc" -eq 130 ] || fail "twice: exit $rc, expected 130 (SIGINT)"
[ ! -e "$out/twice/packing.csv" ] || fail "twice: left packing.csv"
# The packing inside `run` stops the same way; the run's status.json says so and no checkpoint
# poses as a state to resume (nothing had started).
"$exe" run --system C-12-220-0.84 --sector 360 --no-plot --out "$out/run" > "$out/run.stdout" 2> "$out/run.stderr" < /dev/null &
pid=$!
sleep 2
kill -TERM "$pid"
for _ in $(seq 1 100); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
kill -0 "$pid" 2> /dev/null && { kill -KILL "$pid"; fail "run: still packing 10 s after SIGTERM"; }
wait "$pid"; rc=$?
[ "$rc" -eq 143 ] || fail "run: exit $rc, expected 143; stderr: $(cat "$out/run.stderr")"
grep -qE "^run: interrupted by SIGTERM at relaxation step [0-9]+ \(phi 0\.[0-9]+ of 0\.84, [0-9.]+ s\); no checkpoint yet" \
  "$out/run.stderr" || fail "run: unexpected message: $(cat "$out/run.stderr")"
/usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1])); assert s['status']=='interrupted' and not s['complete'], s" \
  "$out/run/status.json" || fail "run: status.json does not say interrupted"
[ ! -e "$out/run/checkpoint.bin" ] && [ ! -e "$out/run/summary.json" ] || fail "run: left a checkpoint or summary"
[ ! -e "$out/run/.blastgran.lock" ] || fail "run: left its folder locked"
echo "signal_pack: ok"
