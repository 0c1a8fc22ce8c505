#!/usr/bin/env bash
# blastgran charge end to end: a centre-initiated TNT cylinder (1D radial and 2D mesh) against
# the exact Taylor wave (shared/reference/README.md recipe), and its CJ state against tnt_jwl.md.
set -euo pipefail
exe="$1"; out="$2"
rm -rf "$out"; mkdir -p "$out"
"$exe" charge --geometry cylinder --model radial --cells 200 --out "$out/radial" > "$out/radial.log" 2>&1 ||
  { cat "$out/radial.log"; exit 1; }
"$exe" charge --geometry cylinder --model mesh --cells 100 --out "$out/mesh" > "$out/mesh.log" 2>&1 ||
  { cat "$out/mesh.log"; exit 1; }
for run in radial mesh; do
  for f in summary.json profiles.csv surface.csv; do
    [ -s "$out/$run/$f" ] || { echo "missing $run/$f"; exit 1; }
  done
done
/usr/bin/python3 - "$out" <<'PY'
import json, sys
radial = json.load(open(sys.argv[1] + "/radial/summary.json"))
mesh = json.load(open(sys.argv[1] + "/mesh/summary.json"))
# CJ state of the LLNL TNT JWL: P_CJ 20.9997 GPa (1e-4 rel), D 6929.4 m/s (0.1 m/s) - tnt_jwl.md.
for s in (radial, mesh):
    assert abs(s["p_cj_Pa"] / 20.9997e9 - 1) < 1e-4, s["p_cj_Pa"]
    assert abs(s["d_cj_m_s"] - 6929.4) < 0.1, s["d_cj_m_s"]
    assert abs(s["energy_error"]) < 5e-3, s["energy_error"]
# Taylor-wave L1(p): <= 5 % at 200 cells per radius (issue 4); the 2D mesh at 100 cells is
# measured at 5.3 %, allow 7 %.
assert radial["l1_pressure_error"] <= 0.05, radial["l1_pressure_error"]
assert mesh["l1_pressure_error"] <= 0.07, mesh["l1_pressure_error"]
print("charge: ok", radial["l1_pressure_error"], mesh["l1_pressure_error"])
PY
