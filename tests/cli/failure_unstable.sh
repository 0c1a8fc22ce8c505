#!/usr/bin/env bash
# A deliberately unstable run: a charge-grain penalty 100x the grain-wall stiffness (the largest
# accepted) and a step of 0.1 of the contact time is far too
# stiff for the DEM step (omega dt >> 2 once the charge touches the grains). The energy then grows
# without a source; the run must stop with exit 3 and one line naming what, where, when and the
# limit, leave a loadable checkpoint of the last good state, and write no NaN anywhere. Resuming
# that checkpoint fails again at the very same step (a bit-identical continuation).
set -euo pipefail
exe="$1"; out="$2"
here="$(cd "$(dirname "$0")" && pwd)"
rm -rf "$out"; mkdir -p "$out"
run=(run --system C-12-24-0.8 --sector 45 --threads 1 --no-plot --vtk-every 0.5 --checkpoint-every 1
     --t-end 3 --penalty-factor 100 --dt-fraction 0.1 --out "$out/run")
set +e; "$exe" "${run[@]}" > "$out/run.log" 2> "$out/run.err"; rc=$?; set -e
cat "$out/run.err"
[ "$rc" -eq 3 ] || { cat "$out/run.log"; echo "exit $rc, expected 3"; exit 1; }
line=$(grep "numerical failure" "$out/run.err")
[ "$(grep -c "numerical failure" "$out/run.err")" -eq 1 ] || { echo "expected one failure line"; exit 1; }
for word in "energy balance error" "exceeds the limit 0.05" "at step" "t/tau" "fastest grain" "last good state"; do
  grep -q "$word" <<< "$line" || { echo "failure line lacks '$word'"; exit 1; }
done
[ ! -e "$out/run/summary.json" ] || { echo "summary.json of a failed run"; exit 1; }
/usr/bin/python3 "$here/check_outputs.py" "$out/run"
/usr/bin/python3 - "$out/run/status.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["status"] == "failed" and not s["complete"], s
# The last good state is older than the failure, by at most the in-memory copy's interval of
# 0.2 tau plus the step that follows its mark (dt = 0.003 tau here): 0.21.
assert s["checkpoint_step"] < s["step"], s
assert s["t_over_tau"] - s["checkpoint_t_over_tau"] <= 0.21, s
PY
step=$(grep -o "at step [0-9]*" <<< "$line")
set +e; "$exe" resume "$out/run" > "$out/resume.log" 2> "$out/resume.err"; rc=$?; set -e
cat "$out/resume.err"
[ "$rc" -eq 3 ] || { cat "$out/resume.log"; echo "resume: exit $rc, expected 3"; exit 1; }
grep -q "$step, " "$out/resume.err" || { echo "the resumed run failed elsewhere than $step"; exit 1; }
grep -q "from step" "$out/resume.log" || { echo "the checkpoint did not load"; exit 1; }
/usr/bin/python3 "$here/check_outputs.py" "$out/run"
echo "failure_unstable: ok"
