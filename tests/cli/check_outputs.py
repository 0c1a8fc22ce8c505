#!/usr/bin/env python3
"""Checks that every result file in a run folder is complete (parses to its end) and holds no
NaN or Inf: CSV rows of the header's width, JSON that loads, VTK XML that closes (binary VTK and
HDF5 frames read back and every array checked). Used by the signal and failure CLI tests."""
import json
import math
import os
import sys


def finite(value, name):
    """json.load reads NaN and Infinity as floats: every number must be finite."""
    if isinstance(value, float):
        assert math.isfinite(value), f"{name}: non-finite number"
    elif isinstance(value, dict):
        for v in value.values():
            finite(v, name)
    elif isinstance(value, list):
        for v in value:
            finite(v, name)


def np_finite(values):
    import numpy as np
    return np.all(np.isfinite(values))


def binary_vtk_finite(path, name):
    """A binary (appended) VTK XML file: read with the vtk module, every array finite."""
    import vtk
    from vtk.util import numpy_support
    reader = vtk.vtkXMLPolyDataReader() if name.endswith(".vtp") else vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    data = reader.GetOutput()
    assert data.GetNumberOfPoints() > 0, f"{name}: no points read"
    assert np_finite(numpy_support.vtk_to_numpy(data.GetPoints().GetData())), f"{name}: non-finite point"
    for attributes in (data.GetPointData(), data.GetCellData()):
        for k in range(attributes.GetNumberOfArrays()):
            values = numpy_support.vtk_to_numpy(attributes.GetArray(k))
            assert np_finite(values), f"{name}: {attributes.GetArrayName(k)} holds NaN or Inf"


# Tables in which NaN is the documented "not found" marker: a band where a wave was not tracked
# (diag/run_analysis.hpp). They are written once, at completion, when a run ends before a kill.
NAN_MEANS_ABSENT = {"bands.csv"}


def check(folder, allow_nan_in_field=False):
    for name in sorted(os.listdir(folder)):
        path = os.path.join(folder, name)
        if name.startswith(".") or name.endswith(".log") or not os.path.isfile(path):
            continue
        if name.endswith(".csv"):
            rows = [r for r in open(path).read().splitlines() if r and not r.startswith("#")]
            width = len(rows[0].split(","))
            for r in rows[1:]:
                cells = r.split(",")
                assert len(cells) == width, f"{name}: a row of {len(cells)} cells for {width} columns"
                if name == "field.csv" and allow_nan_in_field:
                    continue  # NaN marks a band without grains (diag/space_time_field.hpp)
                if name in NAN_MEANS_ABSENT:
                    continue
                for c in cells:
                    try:
                        assert math.isfinite(float(c)), f"{name}: non-finite value {c}"
                    except ValueError:
                        pass
        elif name.endswith(".json"):
            finite(json.load(open(path)), name)
        elif name.endswith((".vtp", ".vtu", ".pvd")):
            data = open(path, "rb").read()
            assert data.rstrip().endswith(b"</VTKFile>"), f"{name} is incomplete"
            if b'format="appended"' in data:
                binary_vtk_finite(path, name)
                continue
            text = data.decode(errors="replace")
            assert "nan" not in text.lower() and "inf" not in text.lower().replace("information", ""), \
                f"{name} holds NaN or Inf"
        elif name.endswith(".h5"):
            import h5py  # python3-h5py
            with h5py.File(path, "r") as f:
                def dataset_finite(key, item):
                    if isinstance(item, h5py.Dataset) and item.dtype.kind == "f":
                        assert np_finite(item[...]), f"{name}:{key} holds NaN or Inf"
                f.visititems(dataset_finite)
    print(f"{folder}: every file complete and finite")


if __name__ == "__main__":
    check(sys.argv[1], allow_nan_in_field="--field-nan-ok" in sys.argv)
