#!/usr/bin/env bash
# ParaView frames in every --vtk-format: a short 45-degree wedge run with each, every frame read
# back (vtk module's XML readers; XDMF via its .xmf and h5py), against the ASCII run (full
# precision): the same frame times, grain and charge counts, array names, and positions within
# float32 rounding (relative 2^-24 per coordinate). The xdmf run ends at t/tau = 0.6 and is
# extended by a resume to 1.2, so its series is also the one SnapshotSeries::restore rebuilt
# (the resume continues from the last checkpoint, taken before the end-of-leg frame at 0.6,
# which the frame at 0.8 replaces: the same series as the uninterrupted run's). Then the shipped
# ParaView script renders the compressed run offscreen (scripts/paraview_run.py, vtk module).
set -euo pipefail
exe="$1"; out="$2"
rm -rf "$out"; mkdir -p "$out"
common=(--sector 45 --vtk-every 0.4 --no-plot --threads 1)
for format in ascii binary compressed; do
  "$exe" run "${common[@]}" --t-end 1.2 --checkpoint-every 0 --vtk-format "$format" --out "$out/$format" > "$out/$format.log" 2>&1 \
    || { cat "$out/$format.log"; exit 1; }
done
if "$exe" run --help | grep -q xdmf && /usr/bin/python3 -c "import h5py" 2> /dev/null; then
  "$exe" run "${common[@]}" --t-end 0.6 --checkpoint-every 1 --vtk-format xdmf --out "$out/xdmf" > "$out/xdmf.log" 2>&1 \
    || { cat "$out/xdmf.log"; exit 1; }
  "$exe" resume "$out/xdmf" --t-end 1.2 --no-plot --threads 1 >> "$out/xdmf.log" 2>&1 || { cat "$out/xdmf.log"; exit 1; }
  formats="binary compressed xdmf"
else
  echo "frames: no HDF5 in this build (or no h5py): xdmf not tested"
  formats="binary compressed"
fi
# The format is checked like every option: one line naming the value, exit 2.
set +e
"$exe" run --vtk-format vtk --out "$out/bad" > "$out/bad.log" 2>&1; rc=$?
set -e
[ "$rc" -eq 2 ] && [ "$(wc -l < "$out/bad.log")" -eq 1 ] && grep -q "'vtk'" "$out/bad.log" \
  || { echo "bad --vtk-format: exit $rc"; cat "$out/bad.log"; exit 1; }

PYTHONPATH="$(dirname "$0")" /usr/bin/python3 - "$out" $formats <<'PY'
import sys
import numpy as np
from read_frames import read_run

folder, formats = sys.argv[1], sys.argv[2:]
reference = read_run(f"{folder}/ascii")
assert len(reference["times"]) == 4, reference["times"]  # t/tau = 0, 0.4, 0.8, 1.2
grain_arrays = {"radius", "velocity", "id", "pressure_Pa", "coordination"}
last = reference["grains"][-1]
assert set(last["arrays"]) == grain_arrays, set(last["arrays"])
assert set(reference["charge"][-1]["arrays"]) == {"pressure_Pa"}
# The new arrays at t/tau = 1.2. The packing starts without overlaps (no contacts, no stress:
# frame 0 is all zeros); the blast wave has compacted part of the ring by now. A grain without
# contacts has exactly zero Love-Weber stress; the compacted grains form a 2D contact network
# (mean coordination of the touching grains between 2 and 6; isostatic frictional discs: 3-4);
# the inner layer, loaded by the charge at GPa pressures, is far above 1 MPa.
z0, p0 = reference["grains"][0]["arrays"]["coordination"], reference["grains"][0]["arrays"]["pressure_Pa"]
assert not z0.any() and not p0.any(), (z0.max(), abs(p0).max())
z, p = last["arrays"]["coordination"], last["arrays"]["pressure_Pa"]
assert (z > 0).sum() > 0.1 * len(z), (z > 0).sum()
assert np.all(p[z == 0] == 0.0), abs(p[z == 0]).max()
assert 2.0 < z[z > 0].mean() < 6.0, z[z > 0].mean()
assert p.max() > 1e6, p.max()
eps = 2.0 ** -24
for fmt in formats:
    run = read_run(f"{folder}/{fmt}")
    assert np.allclose(run["times"], reference["times"], rtol=1e-12, atol=0), (fmt, run["times"])
    for kind in ("grains", "charge"):
        for k, (a, b) in enumerate(zip(run[kind], reference[kind])):
            assert len(a["points"]) == len(b["points"]), (fmt, kind, k)
            assert a["cells"] == b["cells"], (fmt, kind, k, a["cells"], b["cells"])
            assert set(a["arrays"]) == set(b["arrays"]), (fmt, kind, k, set(a["arrays"]), set(b["arrays"]))
            err = np.abs(a["points"] - b["points"])
            assert np.all(err <= eps * np.abs(b["points"])), (fmt, kind, k, (err / np.abs(b["points"] + 1e-300)).max())
            for name, values in b["arrays"].items():
                got = a["arrays"][name].reshape(values.shape)
                assert np.all(np.abs(got - values) <= eps * np.abs(values)), (fmt, kind, k, name)
    print(f"frames: {fmt}: {len(run['times'])} frames of {len(run['grains'][0]['points'])} grains match ascii "
          f"within float32 rounding")
PY
[ -f "$out/binary/grains_0003.vtp" ] && grep -q 'format="appended"' "$out/binary/grains_0003.vtp" \
  && grep -q 'vtkZLibDataCompressor' "$out/compressed/grains_0003.vtp" || { echo "not the asked encodings"; exit 1; }
# The shipped ParaView script: loads the folder, colours grains by pressure, renders one PNG
# (offscreen; VTK's X render window needs a display: without one, our own Xvfb on a display
# number it picks itself, -displayfd, which it writes once it accepts connections).
if [ -z "${DISPLAY:-}" ]; then
  Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp 3> "$out/display" 2> "$out/xvfb.log" &
  xvfb_pid=$!
  trap 'kill "$xvfb_pid" 2> /dev/null || true' EXIT
  for _ in $(seq 300); do [ -s "$out/display" ] && break; sleep 0.1; done
  [ -s "$out/display" ] || { echo "frames: Xvfb did not start"; cat "$out/xvfb.log"; exit 1; }
  export DISPLAY=":$(cat "$out/display")"
fi
script="$(dirname "$0")/../../scripts/paraview_run.py"
/usr/bin/python3 "$script" "$out/compressed" --png "$out/view.png" > "$out/view.log" 2>&1 \
  || { cat "$out/view.log"; exit 1; }
check_png() {
/usr/bin/python3 - "$1" <<'PY'
import sys, vtk
reader = vtk.vtkPNGReader(); reader.SetFileName(sys.argv[1]); reader.Update()
image = reader.GetOutput(); dims = image.GetDimensions()
assert dims[0] >= 400 and dims[1] >= 300, dims
scalars = image.GetPointData().GetScalars()
colours = {tuple(int(scalars.GetComponent(i, c)) for c in range(3)) for i in range(0, scalars.GetNumberOfTuples(), 7)}
# A picture, not a blank window: grains in many colours of the pressure map.
assert len(colours) > 50, len(colours)
print("frames:", sys.argv[1], dims[:2], len(colours), "colours")
PY
}
check_png "$out/view.png"
# With ParaView (pvbatch and python3-paraview, not in CI: see docs/manual/paraview.md) the
# script's ParaView branch too, on the compressed and the xdmf series.
if command -v pvbatch > /dev/null && pvbatch --version > /dev/null 2>&1 \
  && /usr/bin/python3 -c "import paraview" 2> /dev/null; then
  for fmt in compressed $([ -d "$out/xdmf" ] && echo xdmf); do
    pvbatch "$script" "$out/$fmt" --png "$out/pv_$fmt.png" > "$out/pv_$fmt.log" 2>&1 \
      || { cat "$out/pv_$fmt.log"; exit 1; }
    check_png "$out/pv_$fmt.png"
  done
else
  echo "frames: no ParaView here: its branch of paraview_run.py not run"
fi
echo "frames: ok"
