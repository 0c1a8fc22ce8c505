#!/usr/bin/env bash
# The automatic run length (issue 12): a thin ring, C-12-15-0.8, whose detonation reaches the
# grains at R_in / D = 6.67 tau, ended at the old fixed 5 tau with V_mean = 0. With --t-end left
# at 0 (auto) it runs past the BW's arrival at the outer surface and the RW's return, and the ring
# moves; with a t_end before the breakout the run says that the grains never moved.
set -euo pipefail
exe="$1"; out="$2"
rm -rf "$out"; mkdir -p "$out"
"$exe" run --system C-12-15-0.8 --vtk-every 0 --no-plot --out "$out/auto" > "$out/auto.log" 2> "$out/auto.err" \
  || { cat "$out/auto.log" "$out/auto.err"; exit 1; }
! grep -q "never moved" "$out/auto.err" || { echo "auto run warns that its grains never moved"; exit 1; }
"$exe" run --system C-12-15-0.8 --t-end 3 --vtk-every 0 --no-plot --out "$out/short" > "$out/short.log" \
  2> "$out/short.err" || { cat "$out/short.log" "$out/short.err"; exit 1; }
grep -q "warning: the grains of C-12-15-0.8 never moved .* by t_end = 3 tau = 0.7787 us; the detonation reaches them at 6.671 tau: give a longer --t-end, or 0 for the automatic 13.5 tau" "$out/short.err" \
  || { echo "no never-moved warning:"; cat "$out/short.err"; exit 1; }
/usr/bin/python3 - "$out/auto/summary.json" "$out/short/summary.json" <<'PY'
import json, math, sys
auto, short = (json.load(open(p)) for p in sys.argv[1:])
# The rule of model/run_length.hpp, recomputed here from its stated inputs: Eq. 5 tau, D = 6930 m/s,
# 22 charge zones (12 mm / 0.55 mm), V~_BW = 0.75 x (0.14 at 0.52 ... 0.51 at 0.84, ln-linear),
# V~_RW = 0.75 x 0.42, 0.5 tau margin, rounded up to tenths.
tau = 3e-3 / (3.22 * math.sqrt(21e9 / 1630))
assert abs(auto["tau_s"] / tau - 1) < 1e-9, auto["tau_s"]
t_dw = 12e-3 / 6930 / tau
breakout = t_dw + 1.5 * (12e-3 / 22) / 6930 / tau
V_BW = 0.75 * 0.14 * math.exp(math.log(0.51 / 0.14) / 0.32 * (0.8 - 0.52))
t_end = math.ceil(10 * (max(breakout, t_dw + 1 / V_BW) + 1 / (0.75 * 0.42) + 0.5)) / 10
assert auto["t_end_auto"] is True and abs(auto["t_end_over_tau"] - t_end) < 1e-9, (auto["t_end_over_tau"], t_end)
assert auto["t_end_over_tau"] > t_dw + 5, auto["t_end_over_tau"]  # past the breakout by far
# The ring moved: well on its way to the Gurney velocity (thin ring, M/C = 1.9).
assert auto["grains_moved"] is True and auto["V_mean_m_s"] > 0.5 * auto["V_G_phi_m_s"], auto["V_mean_m_s"]
# The short run ended before the breakout: exactly at rest, and it says so.
assert short["t_end_auto"] is False and short["t_end_over_tau"] == 3.0, short["t_end_over_tau"]
assert short["grains_moved"] is False and short["V_mean_m_s"] == 0.0, short
print("t_end_auto: ok, t_end", auto["t_end_over_tau"], "tau, V_mean", auto["V_mean_con_m_s"], "m/s")
PY
