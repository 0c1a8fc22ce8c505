#!/usr/bin/env bash
# The output folder belongs to the user (issue 13): no shell between a folder name and the OS,
# one run at a time per folder, only our own temporaries deleted, no resume of another run's
# checkpoint, integer seeds, and a status that says 'failed' on every failing exit path.
set -euo pipefail
exe="$1"; out="$2"
rm -rf "$out"; mkdir -p "$out"; cd "$out"
short=(--system C-12-24-0.8 --sector 45 --threads 1 --vtk-every 0.1 --checkpoint-every 0.1)
status_of() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['status'])" "$1"; }
die() { echo "output_folder: $*" >&2; exit 1; }

# 1. A quote in the folder name reaches no shell (the plot step once built a command line).
evil="x'; touch PWNED; echo '"
"$exe" run "${short[@]}" --t-end 0.2 --out "$evil" > evil.log 2>&1 || { cat evil.log; die "run into '$evil' failed"; }
[ ! -e PWNED ] && [ ! -e "$evil/PWNED" ] || die "a shell ran the folder name"
[ -f "$evil/summary.json" ] || die "no summary in '$evil'"
"$exe" resume "$evil" --t-end 0.3 > evil-resume.log 2>&1 || { cat evil-resume.log; die "resume of '$evil' failed"; }
[ ! -e PWNED ] || die "resume: a shell ran the folder name"
printf 'system = C-12-24-0.8\nsector = 45\nt-end = 0.2\nout = %s-config\n' "$evil" > evil.ini
"$exe" run --config evil.ini --threads 1 > evil-config.log 2>&1 || { cat evil-config.log; die "run --config with out = '$evil-config' failed"; }
[ ! -e PWNED ] && [ -f "$evil-config/summary.json" ] || die "config: a shell ran the folder name, or no summary"

# 2. Two runs into one folder: the second is refused while the first holds the lock.
"$exe" run "${short[@]}" --t-end 3 --no-plot --out locked > first.log 2>&1 &
first=$!
for _ in $(seq 1 600); do [ -f locked/.blastgran.lock ] && break; sleep 0.05; done
set +e; "$exe" run "${short[@]}" --t-end 0.2 --no-plot --out locked > second.log 2> second.err; rc=$?; set -e
[ "$rc" -eq 2 ] || die "second run into a locked folder: exit $rc, expected 2"
grep -q "output folder 'locked' is in use by another blastgran run (pid $first)" second.err ||
  { cat second.err; die "the refusal does not name the holder's pid $first"; }
wait "$first" || { cat first.log; die "the first run failed"; }
[ ! -e locked/.blastgran.lock ] || die "the lock file stayed after the run"
grep -q '"seed": 1,' locked/summary.json || die "summary.json lost the first run's seed"

# 3. Only the temporaries of our own atomic writes are removed at the start of a run.
mkdir -p mine
user_files=(.thesis.tmp.docx .vimrc.tmp .notes.csv.tmp.abcdef .field.csv.tmp)
for f in "${user_files[@]}" .summary.json.tmp.Ab3xYz .grains_0003.vtp.tmp.q1W2e3; do echo data > "mine/$f"; done
"$exe" run "${short[@]}" --t-end 0.1 --no-plot --out mine > mine.log 2>&1 || { cat mine.log; die "run into mine failed"; }
for f in "${user_files[@]}"; do [ -f "mine/$f" ] || die "the run deleted the user's file $f"; done
[ ! -e mine/.summary.json.tmp.Ab3xYz ] && [ ! -e mine/.grains_0003.vtp.tmp.q1W2e3 ] || die "our stale temporaries stayed"

# 4. Resume refuses another run's checkpoint in this folder.
"$exe" run "${short[@]}" --t-end 0.2 --no-plot --seed 2 --out other > other.log 2>&1 || die "run 'other' failed"
cp other/checkpoint.bin mine/checkpoint.bin
set +e; "$exe" resume mine --t-end 0.3 > mix.log 2> mix.err; rc=$?; set -e
[ "$rc" -eq 2 ] && grep -q "is the checkpoint of run [0-9a-f]\{16\}, but the folder holds run" mix.err ||
  { cat mix.err; die "resume of a foreign checkpoint: exit $rc"; }
# ... but a checkpoint copied alone into an empty folder resumes.
mkdir -p alone && cp other/checkpoint.bin alone/
"$exe" resume alone --t-end 0.3 > alone.log 2>&1 || { cat alone.log; die "a lone checkpoint did not resume"; }

# 5. Seeds are integers in the summary, even above 2^53.
"$exe" run "${short[@]}" --t-end 0.1 --no-plot --seed 18446744073709551615 --out seed > seed.log 2>&1 ||
  { cat seed.log; die "the 2^64-1 seed failed"; }
grep -q '"seed": 18446744073709551615,' seed/summary.json || die "seed 2^64-1 not kept as an integer"

# 6. A write that fails (here: a file-size limit, as on a full disk) leaves status 'failed', the
#    error on stderr, and no temporary.
set +e
(trap '' XFSZ; ulimit -f 64; exec "$exe" run "${short[@]}" --t-end 0.3 --no-plot --out full) > full.log 2> full.err
rc=$?; set -e
[ "$rc" -eq 2 ] || { cat full.err; die "a failing write: exit $rc, expected 2"; }
grep -q "File too large" full.err || { cat full.err; die "the failing write is not named"; }
[ "$(status_of full/status.json)" = failed ] || die "status after a failing write: $(status_of full/status.json)"
[ -z "$(find full -name '.*.tmp.*')" ] || die "a failing write left a temporary: $(find full -name '.*.tmp.*')"

# 7. SIGHUP (a closed terminal) interrupts like SIGTERM: checkpoint, status, exit 129.
"$exe" run "${short[@]}" --t-end 5 --no-plot --out hup > hup.log 2>&1 &
pid=$!
for _ in $(seq 1 600); do [ -f hup/checkpoint.bin ] && break; sleep 0.05; done
sleep 0.3; kill -HUP "$pid"
set +e; wait "$pid"; rc=$?; set -e
if [ ! -f hup/summary.json ]; then  # (a very fast machine may have finished first)
  [ "$rc" -eq 129 ] || { cat hup.log; die "SIGHUP: exit $rc, expected 129"; }
  [ "$(status_of hup/status.json)" = interrupted ] || die "SIGHUP: status $(status_of hup/status.json)"
fi
echo "output_folder: ok"
