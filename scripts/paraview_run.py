#!/usr/bin/env python3
"""Shows a blastgran run in ParaView: the grains as discs/spheres of their radius coloured by
their Love-Weber pressure (pressure_Pa), and the charge coloured by its element pressure.

  pvpython scripts/paraview_run.py OUT/run                 # ParaView: builds the pipeline
  pvbatch scripts/paraview_run.py OUT/run --png view.png   # ... and saves the last frame
  /usr/bin/python3 scripts/paraview_run.py OUT/run --png view.png [--frame K] [--range LO HI]

In the ParaView GUI: View > Python Shell > Run Script (the folder is asked for with
BLASTGRAN_RUN=OUT/run in the environment, or edit RUN below). It opens grains.pvd + charge.pvd
(--vtk-format ascii | binary | compressed) or blast.xmf (--vtk-format xdmf). A python3 that
imports paraview.simple (Debian: python3-paraview) takes the ParaView branch; without it (the
vtk module alone, python3-vtk9) it renders one frame of a .pvd series offscreen to the PNG.
Either needs an X display or xvfb-run -a. See docs/manual/paraview.md."""
import argparse
import os
import sys
import xml.etree.ElementTree as ET

RUN = os.environ.get("BLASTGRAN_RUN", "out/default")


def arguments(argv):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("folder", nargs="?", default=RUN, help="run folder (blastgran run --out)")
    parser.add_argument("--png", help="save a picture of the frame here")
    parser.add_argument("--frame", type=int, default=-1, help="frame index (default: the last)")
    parser.add_argument("--size", default="1200x900", help="picture size WxH [pixels]")
    parser.add_argument("--range", nargs=2, type=float, metavar=("P_MIN", "P_MAX"),
                        help="pressure colour range [Pa] (default: the grains' range in the frame)")
    return parser.parse_args(argv)


def series_files(folder):
    xmf = os.path.join(folder, "blast.xmf")
    if os.path.exists(xmf):
        return {"xdmf": xmf}
    grains, charge = os.path.join(folder, "grains.pvd"), os.path.join(folder, "charge.pvd")
    if not os.path.exists(grains):
        sys.exit(f"paraview_run: no grains.pvd or blast.xmf in '{folder}' (was it run with --vtk-every 0?)")
    return {"grains": grains, "charge": charge}


def with_paraview(args, size):
    import paraview.simple as pv

    files = series_files(args.folder)
    if "xdmf" in files:
        reader = pv.XDMFReader(FileNames=[files["xdmf"]])  # a multiblock: "grains" and "charge"
        grains = pv.ExtractBlock(Input=reader, Selectors=["/Root/grains"])
        charge = pv.ExtractBlock(Input=reader, Selectors=["/Root/charge"])
    else:
        grains = pv.PVDReader(FileName=files["grains"])
        charge = pv.PVDReader(FileName=files["charge"])
    view = pv.GetActiveViewOrCreate("RenderView")
    scene = pv.GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    times = list(pv.GetTimeKeeper().TimestepValues or [])
    if times:
        scene.AnimationTime = times[args.frame]
    g = pv.Show(grains, view)
    g.SetRepresentationType("Point Gaussian")  # each grain a disc of its own radius [m]
    g.ShaderPreset = "Plain circle"
    g.ScaleByArray = 1
    g.SetScaleArray = ["POINTS", "radius"]
    g.UseScaleFunction = 0  # the radius as it is, not through a transfer function
    g.GaussianRadius = 1.0
    pv.ColorBy(g, ("POINTS", "pressure_Pa"))
    lut = pv.GetColorTransferFunction("pressure_Pa")  # one map for grains and charge
    lut.ApplyPreset("Viridis (matplotlib)", True)
    g.SetScalarBarVisibility(view, True)
    c = pv.Show(charge, view)
    pv.ColorBy(c, ("CELLS", "pressure_Pa"))
    # The grains' range at this frame (showing the charge would otherwise stretch it to the
    # products' GPa), kept fixed while stepping through time.
    if args.range:
        low, high = args.range
    else:
        grains.UpdatePipeline(times[args.frame] if times else 0.0)
        low, high = grains.PointData["pressure_Pa"].GetRange()
    lut.AutomaticRescaleRangeMode = "Never"
    lut.RescaleTransferFunction(low, high)
    view.InteractionMode = "2D"
    pv.ResetCamera(view)
    if args.png:
        pv.SaveScreenshot(args.png, view, ImageResolution=list(size))
    pv.Render(view)


def read_vtk_frame(pvd, frame):
    import vtk

    folder = os.path.dirname(pvd)
    entries = [(float(d.get("timestep")), d.get("file")) for d in ET.parse(pvd).getroot().iter("DataSet")]
    if not entries:
        sys.exit(f"paraview_run: '{pvd}' lists no frames")
    time, file = entries[frame]
    reader = vtk.vtkXMLPolyDataReader() if file.endswith(".vtp") else vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(os.path.join(folder, file))
    reader.Update()
    return time, reader.GetOutput()


def with_vtk(args, size):
    import vtk

    files = series_files(args.folder)
    if "xdmf" in files:
        sys.exit("paraview_run: blast.xmf needs ParaView (pvpython); the vtk module has no XDMF reader here")
    time, grains = read_vtk_frame(files["grains"], args.frame)
    _, charge = read_vtk_frame(files["charge"], args.frame)
    lut = vtk.vtkLookupTable()
    lut.SetRange(*(args.range or grains.GetPointData().GetArray("pressure_Pa").GetRange()))
    lut.SetHueRange(0.667, 0.0)  # blue (0) to red (high)
    lut.Build()
    # Grains: a disc (2D) / sphere glyph of each grain's radius, coloured by pressure_Pa.
    grains.GetPointData().SetActiveScalars("radius")
    glyph = vtk.vtkGlyph3DMapper()
    glyph.SetInputData(grains)
    sphere = vtk.vtkSphereSource()
    sphere.SetRadius(1.0)
    sphere.SetThetaResolution(12)
    sphere.SetPhiResolution(8)
    glyph.SetSourceConnection(sphere.GetOutputPort())
    glyph.SetScaleArray("radius")
    glyph.SetScaleModeToScaleByMagnitude()
    glyph.SetScalarModeToUsePointFieldData()
    glyph.SelectColorArray("pressure_Pa")
    glyph.SetLookupTable(lut)
    glyph.SetUseLookupTableScalarRange(True)
    grain_actor = vtk.vtkActor()
    grain_actor.SetMapper(glyph)
    mesh = vtk.vtkDataSetMapper()
    mesh.SetInputData(charge)
    mesh.SetScalarModeToUseCellFieldData()
    mesh.SelectColorArray("pressure_Pa")
    mesh.SetLookupTable(lut)
    mesh.SetUseLookupTableScalarRange(True)
    charge_actor = vtk.vtkActor()
    charge_actor.SetMapper(mesh)
    bar = vtk.vtkScalarBarActor()
    bar.SetLookupTable(lut)
    bar.SetTitle("pressure [Pa]")
    renderer = vtk.vtkRenderer()
    renderer.SetBackground(1, 1, 1)
    for actor in (grain_actor, charge_actor, bar):
        renderer.AddActor(actor)
    renderer.ResetCamera()
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(*size)
    window.AddRenderer(renderer)
    window.Render()
    if args.png:
        shot = vtk.vtkWindowToImageFilter()
        shot.SetInput(window)
        shot.Update()
        writer = vtk.vtkPNGWriter()
        writer.SetFileName(args.png)
        writer.SetInputConnection(shot.GetOutputPort())
        writer.Write()
        print(f"paraview_run: frame at t = {time:.4g} s, {grains.GetNumberOfPoints()} grains -> {args.png}")


def main(argv):
    args = arguments(argv)
    size = tuple(int(v) for v in args.size.split("x"))
    try:
        import paraview.simple  # noqa: F401  (pvpython, or ParaView's Python shell)
    except ImportError:
        return with_vtk(args, size)
    return with_paraview(args, size)


if __name__ == "__main__":
    main(sys.argv[1:])
