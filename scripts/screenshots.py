# The user guide's ParaView pictures (docs/user-guide.md), rendered by ParaView itself from a
# finished sph-run folder. Run through scripts/make-screenshots.sh (pvbatch under xvfb-run):
#     pvbatch scripts/screenshots.py RUN_DIR OUT_DIR [TIME]
# Each picture is what the guide tells the user to open, with the same readers and filters.
import os
import sys

from paraview.simple import (XDMFReader, PVDReader, XMLPolyDataReader, XMLUnstructuredGridReader,
                             Threshold, Calculator, Show, Hide, ColorBy, GetActiveViewOrCreate,
                             GetColorTransferFunction, GetScalarBar, SaveScreenshot,
                             UpdatePipeline)

run_dir, out_dir = sys.argv[1], sys.argv[2]
time = float(sys.argv[3]) if len(sys.argv) > 3 else None
os.makedirs(out_dir, exist_ok=True)

view = GetActiveViewOrCreate('RenderView')
view.ViewSize = [1400, 800]
view.OrientationAxesVisibility = 1
view.Background = [1, 1, 1]
try:  # ParaView 5.10+: the palette's background unless told otherwise
    view.UseColorPaletteForBackground = 0
except AttributeError:
    pass


def camera_from_side_above(source):
    # From the left bank (-y), upstream and above, looking at the middle of the scene.
    b = source.GetDataInformation().GetBounds()
    c = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2]
    L = max(b[1] - b[0], b[3] - b[2], b[5] - b[4])
    view.CameraFocalPoint = c
    view.CameraPosition = [c[0] - 0.45 * L, c[1] - 0.85 * L, c[2] + 0.55 * L]
    view.CameraViewUp = [0, 0, 1]
    view.CameraViewAngle = 30


def dark_scalar_bar(display, array):
    display.SetScalarBarVisibility(view, True)
    bar = GetScalarBar(GetColorTransferFunction(array), view)
    bar.TitleColor = [0, 0, 0]
    bar.LabelColor = [0, 0, 0]
    bar.Title = array


def save(name):
    path = os.path.join(out_dir, name)
    SaveScreenshot(path, view, ImageResolution=view.ViewSize)
    print('wrote', path)


# 1. The geometry: the surfaces handed to sph-wall, coloured by body.
surfaces = XMLPolyDataReader(FileName=[os.path.join(run_dir, 'surfaces.vtp')])
sd = Show(surfaces, view)
ColorBy(sd, ('CELLS', 'body'))
sd.RescaleTransferFunctionToDataRange(True)
camera_from_side_above(surfaces)
save('spillway_surfaces.png')

# 2. The particles at t = 0: the water in the reservoir and the wall layers, coloured by kind.
Hide(surfaces, view)
walls = XMLUnstructuredGridReader(FileName=[os.path.join(run_dir, 'walls.vtu')])
fluid = XMLUnstructuredGridReader(FileName=[os.path.join(run_dir, 'fluid.vtu')])
for src in (walls, fluid):
    d = Show(src, view)
    d.SetRepresentationType('Points')
    d.PointSize = 2
    ColorBy(d, ('POINTS', 'kind'))
    d.RescaleTransferFunctionToDataRange(True)
kind_lut = GetColorTransferFunction('kind')
kind_lut.RescaleTransferFunction(0.0, 2.0)  # 0 fluid, 1 wall, 2 fictitious (docs/file-format.md)
dark_scalar_bar(d, 'kind')
save('spillway_particles.png')
Hide(walls, view)
Hide(fluid, view)

# 3. The flow: the snapshot series, the water alone (kind = 0), coloured by speed, over the
# surfaces.
series = XDMFReader(FileNames=[os.path.join(run_dir, 'out', 'particles.xmf')])
times = series.TimestepValues
t = times[-1] if time is None else min(times, key=lambda x: abs(x - time))
view.ViewTime = t
water = Threshold(Input=series, Scalars=['POINTS', 'kind'])
try:
    water.LowerThreshold, water.UpperThreshold = 0, 0
except AttributeError:
    water.ThresholdRange = [0, 0]
speed = Calculator(Input=water, ResultArrayName='speed', Function='mag(velocity)')
UpdatePipeline(time=t, proxy=speed)
sd = Show(surfaces, view)
ColorBy(sd, None)
sd.DiffuseColor = [0.8, 0.8, 0.78]
sd.Opacity = 0.6
wd = Show(speed, view)
wd.SetRepresentationType('Points')
wd.PointSize = 4
ColorBy(wd, ('POINTS', 'speed'))
wd.RescaleTransferFunctionToDataRange(True)
dark_scalar_bar(wd, 'speed')
GetColorTransferFunction('speed').ApplyPreset('Turbo', True)
save('spillway_flow.png')

# 4. The wall pressure on the spillway at that time (sph-post pressure-map), from above: the
# floor of the reservoir, the chute and the bucket between the side walls. The colour range stops
# at 100 kPa (ten metres of water): single-particle spikes of the impact would wash it out.
Hide(speed, view)
Hide(surfaces, view)
pmap = PVDReader(FileName=os.path.join(run_dir, 'post', 'pressure_spillway.pvd'))
UpdatePipeline(time=t, proxy=pmap)
pd = Show(pmap, view)
arrays = [a.Name for a in pmap.PointData]
field = 'p' if 'p' in arrays else arrays[0]
ColorBy(pd, ('POINTS', field))
GetColorTransferFunction(field).RescaleTransferFunction(0.0, 1.0e5)
dark_scalar_bar(pd, field)
b = pmap.GetDataInformation().GetBounds()
c = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2]
L = max(b[1] - b[0], b[3] - b[2])
view.CameraFocalPoint = c
view.CameraPosition = [c[0] - 0.25 * L, c[1] - 0.45 * L, c[2] + 1.1 * L]
view.CameraViewUp = [0, 0, 1]
save('spillway_pressure.png')
