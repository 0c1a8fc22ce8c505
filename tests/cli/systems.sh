#!/usr/bin/env bash
# blastgran systems lists the paper's 23 systems from the library; its M/C (Eq. 1) and tau
# (Eq. 5) match the independent reference shared/reference/systems.csv (3 and 4 decimals there;
# asserted to half a unit of that digit plus our own rounding), its labels are the reference's (whose
# "C-12-50-0.60" spells phi0 with a trailing zero), and every automatic t_end lies past the
# detonation's arrival at the grains (t_DW,in / tau of the reference) and within 100 tau.
set -euo pipefail
exe="$1"; out="$2"
here="$(cd "$(dirname "$0")/../.." && pwd)"
reference="$here/../shared/reference/systems.csv"
[ -f "$reference" ] || reference="/work/shared/reference/systems.csv"
rm -rf "$out"; mkdir -p "$out"
"$exe" systems --csv > "$out/systems.csv"
"$exe" systems > "$out/systems.txt"
grep -q "^C-12-50-0.84 " "$out/systems.txt" || { echo "table lacks C-12-50-0.84"; cat "$out/systems.txt"; exit 1; }
/usr/bin/python3 - "$out/systems.csv" "$reference" <<'PY'
import csv, sys
ours = list(csv.DictReader(open(sys.argv[1])))
ref = list(csv.DictReader(line for line in open(sys.argv[2]) if not line.startswith("#")))
canon = lambda label: "-".join(label.split("-")[:3] + [f"{float(label.split('-')[3]):g}"])
assert len(ours) == 23 and len(ref) == 23, (len(ours), len(ref))
ref = {canon(r["label"]): r for r in ref}
for r in ours:
    q = ref[r["label"]]
    assert abs(float(r["M_over_C"]) - float(q["MC"])) <= 0.00055 + 1e-9, (r["label"], r["M_over_C"], q["MC"])
    assert abs(float(r["tau_us"]) - float(q["tau_us"])) <= 0.000055 + 1e-9, (r["label"], r["tau_us"], q["tau_us"])
    assert abs(float(r["V_G_phi_m_s"]) - float(q["VG_phi"])) <= 0.0055 + 1e-9, (r["label"], r["V_G_phi_m_s"])
    assert r["status"] == q["status"], (r["label"], r["status"], q["status"])
    t_end = float(r["t_end_auto_over_tau"])
    assert float(q["t_DW_in_over_tau"]) < float(r["t_BW_out_over_tau"]) < float(r["t_RW_in_over_tau"]) < t_end <= 100, r
    # Grain estimate of the full body: the reference's N_full within 0.5 % (same sizes, same formula).
    assert abs(float(r["grains_full"]) / float(q["N_full"]) - 1) < 0.005, (r["label"], r["grains_full"], q["N_full"])
print("systems: ok, 23 systems match shared/reference/systems.csv")
PY
