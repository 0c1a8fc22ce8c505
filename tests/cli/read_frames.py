"""Reads every ParaView frame of a run folder back, as ParaView would, and returns them as
{"times": [...], "grains": [{"points": (n, 3) array, "arrays": {name: array}}], "charge": [...]}.

VTK XML series (grains.pvd + charge.pvd) go through the vtk module's XML readers
(vtkXMLPolyDataReader, vtkXMLUnstructuredGridReader); the .pvd list is read as XML (vtkPVDReader
is ParaView's, not in the vtk module). XDMF (blast.xmf) goes through vtkXdmfReader (the
XDMF 2 reader ParaView uses) when the vtk module has it (ParaView's, python3-paraview; Debian's
python3-vtk9 9.1 has none); always, the .xmf is also read as XML and every DataItem it names is
opened with h5py, checking its shape and type against the Dimensions / NumberType / Precision the
.xmf declares (what an XDMF reader relies on).
Run with /usr/bin/python3 (the vtk module is python3-vtk9)."""
import os
import xml.etree.ElementTree as ET

import numpy as np


def _vtk_dataset(path):
    import vtk
    from vtk.util import numpy_support

    reader = vtk.vtkXMLPolyDataReader() if path.endswith(".vtp") else vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    data = reader.GetOutput()
    assert data is not None and data.GetNumberOfPoints() > 0, f"{path}: no points read"
    out = {"points": numpy_support.vtk_to_numpy(data.GetPoints().GetData()).astype(float), "arrays": {},
           "types": {}, "cells": data.GetNumberOfCells()}
    for attributes, kind in ((data.GetPointData(), "point"), (data.GetCellData(), "cell")):
        for k in range(attributes.GetNumberOfArrays()):
            array = attributes.GetArray(k)
            out["arrays"][array.GetName()] = numpy_support.vtk_to_numpy(array).astype(float)
            out["types"][array.GetName()] = array.GetDataTypeAsString()
    return out


def _pvd(path):
    folder = os.path.dirname(path)
    entries = [(float(d.get("timestep")), os.path.join(folder, d.get("file")))
               for d in ET.parse(path).getroot().iter("DataSet")]
    return [t for t, _ in entries], [_vtk_dataset(f) for _, f in entries]


_H5_KINDS = {("Float", "4"): np.float32, ("Float", "8"): np.float64, ("Int", "4"): np.int32,
             ("Int", "8"): np.int64, ("UChar", "1"): np.uint8}


def _xdmf_item(item, folder, files):
    import h5py

    file, name = item.text.strip().split(":", 1)
    if file not in files:
        files[file] = h5py.File(os.path.join(folder, file), "r")
    data = files[file][name][...]
    dims = tuple(int(d) for d in item.get("Dimensions").split())
    assert data.shape == dims or (len(dims) == 1 and data.shape == (dims[0],)), (name, data.shape, dims)
    kind = _H5_KINDS[(item.get("NumberType"), item.get("Precision"))]
    assert data.dtype == kind, (name, data.dtype, kind)
    return data


def _block_frame(data):
    from vtk.util import numpy_support

    frame = {"points": numpy_support.vtk_to_numpy(data.GetPoints().GetData()).astype(float), "arrays": {},
             "types": {}}
    for attributes in (data.GetPointData(), data.GetCellData()):
        for k in range(attributes.GetNumberOfArrays()):
            frame["arrays"][attributes.GetArrayName(k)] = numpy_support.vtk_to_numpy(attributes.GetArray(k)).astype(float)
    return frame


def _xdmf_vtk(path):
    """The .xmf through VTK's XDMF 2 reader (ParaView's "XDMF Reader"): one multiblock of the
    blocks grains and charge per time step."""
    import vtk

    reader = vtk.vtkXdmfReader()
    reader.SetFileName(path)
    reader.UpdateInformation()
    times = list(reader.GetOutputInformation(0).Get(vtk.vtkStreamingDemandDrivenPipeline.TIME_STEPS()))
    series = {"grains": (times, []), "charge": (times, [])}
    for t in times:
        reader.UpdateTimeStep(t)
        blocks = reader.GetOutputDataObject(0)
        for b in range(blocks.GetNumberOfBlocks()):
            name = blocks.GetMetaData(b).Get(vtk.vtkCompositeDataSet.NAME())
            data = blocks.GetBlock(b)
            frame = _block_frame(data)
            # The grains are one Polyvertex cell of all points; count them as VTK's XML series do.
            frame["cells"] = data.GetNumberOfPoints() if name == "grains" else data.GetNumberOfCells()
            series[name][1].append(frame)
    return series


def _xdmf(path):
    import vtk

    if hasattr(vtk, "vtkXdmfReader"):  # ParaView's vtk (python3-paraview), not Debian's python3-vtk9
        _xdmf_h5py(path)  # the declared shapes and types against the HDF5 datasets, too
        print("read_frames: blast.xmf read with vtkXdmfReader")
        return _xdmf_vtk(path)
    print("read_frames: no vtkXdmfReader in this vtk: blast.xmf read as XML + h5py")
    return _xdmf_h5py(path)


def _xdmf_h5py(path):
    folder, files = os.path.dirname(path), {}
    root = ET.parse(path).getroot()
    series = {}
    for collection in root.find("Domain").findall("Grid"):
        times, frames = [], []
        for grid in collection.findall("Grid"):
            times.append(float(grid.find("Time").get("Value")))
            frame = {"points": _xdmf_item(grid.find("Geometry/DataItem"), folder, files).astype(float),
                     "arrays": {}, "types": {}}
            topology = grid.find("Topology")
            if topology.get("TopologyType") == "Polyvertex":
                assert int(topology.get("NodesPerElement")) == len(frame["points"]), "Polyvertex count"
                frame["cells"] = len(frame["points"])
            else:
                cells = _xdmf_item(topology.find("DataItem"), folder, files)
                assert cells.shape[0] == int(topology.get("NumberOfElements"))
                assert cells.min() >= 0 and cells.max() < len(frame["points"]), "cell node outside the nodes"
                frame["cells"] = cells.shape[0]
            for attribute in grid.findall("Attribute"):
                frame["arrays"][attribute.get("Name")] = _xdmf_item(attribute.find("DataItem"), folder,
                                                                    files).astype(float)
            frames.append(frame)
        series[collection.get("Name")] = (times, frames)
    for f in files.values():
        f.close()
    return series


def read_run(folder):
    """Every frame of the run in `folder`, whichever format it wrote."""
    xmf = os.path.join(folder, "blast.xmf")
    if os.path.exists(xmf):
        series = _xdmf(xmf)
        times, grains = series["grains"]
        charge_times, charge = series["charge"]
    else:
        times, grains = _pvd(os.path.join(folder, "grains.pvd"))
        charge_times, charge = _pvd(os.path.join(folder, "charge.pvd"))
    assert charge_times == times, "grains and charge frames at different times"
    return {"times": times, "grains": grains, "charge": charge}
