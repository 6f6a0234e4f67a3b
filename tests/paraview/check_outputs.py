# Opens a run folder's outputs with ParaView's own readers, as a user's ParaView does, and
# checks their values (run by pvbatch through scripts/paraview-python.sh;
# tests/paraview/test_outputs.sh makes the run). Arguments: RUN_DIR RHO0 G LEVEL DR.
# Exit 1 with one line per failure.
import glob
import os
import sys

from paraview.simple import PVDReader, UpdatePipeline, XDMFReader, XMLPolyDataReader, \
    XMLUnstructuredGridReader, servermanager

run, rho0, g, level, dr = sys.argv[1], *map(float, sys.argv[2:6])
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def fetch(reader, t=None):
    if t is None:
        UpdatePipeline(proxy=reader)
    else:
        UpdatePipeline(time=t, proxy=reader)
    return servermanager.Fetch(reader)


# The stage outputs (.vtu, .vtp): their particle and triangle counts.
fluid = fetch(XMLUnstructuredGridReader(FileName=[os.path.join(run, "fluid.vtu")]))
walls = fetch(XMLUnstructuredGridReader(FileName=[os.path.join(run, "walls.vtu")]))
surfaces = fetch(XMLPolyDataReader(FileName=[os.path.join(run, "surfaces.vtp")]))
check(fluid.GetNumberOfPoints() > 0, f"fluid.vtu: {fluid.GetNumberOfPoints()} particles")
check(walls.GetNumberOfPoints() > 0, f"walls.vtu: {walls.GetNumberOfPoints()} particles")
check(surfaces.GetNumberOfCells() > 0, f"surfaces.vtp: {surfaces.GetNumberOfCells()} triangles")

# The solver's XDMF: one time step per snapshot, every particle, the hydrostatic start.
snaps = sorted(glob.glob(os.path.join(run, "out", "snap_*.h5")))
xdmf = XDMFReader(FileNames=[os.path.join(run, "out", "particles.xmf")])
xdmf.UpdatePipelineInformation()
times = list(xdmf.TimestepValues)
check(len(times) == len(snaps) and len(snaps) >= 2,
      f"particles.xmf: {len(times)} time steps for {len(snaps)} snapshots")
check(times == sorted(times) and times[0] == 0, f"particles.xmf: times {times} rise from 0")
n0 = fluid.GetNumberOfPoints() + walls.GetNumberOfPoints()
for t in times:
    d = fetch(xdmf, t)
    pd = d.GetPointData()
    names = [pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())]
    check(d.GetNumberOfPoints() == n0, f"t = {t:g} s: {d.GetNumberOfPoints()} particles (inputs {n0})")
    check(all(a in names for a in ("kind", "velocity", "density", "pressure")),
          f"t = {t:g} s: point arrays {names}")
    lo, hi = pd.GetArray("density").GetRange()
    check(0.98 * rho0 < lo and hi < 1.02 * rho0, f"t = {t:g} s: density in [{lo:.2f}, {hi:.2f}] kg/m^3")
    if t == 0:  # hydrostatic start: the deepest fluid particle near rho0 g (level - dr/2), plus
        # about 0.5 % from the water's own compression (the exact hydrostatic density, dp = rho g dz)
        kind, p = pd.GetArray("kind"), pd.GetArray("pressure")
        pmax = max(p.GetValue(i) for i in range(d.GetNumberOfPoints()) if kind.GetValue(i) == 0)
        expected = rho0 * g * (level - dr / 2)
        check(abs(pmax / expected - 1) < 0.01,
              f"t = 0: largest fluid pressure {pmax:.2f} Pa (rho0 g (H - dr/2) = {expected:.2f} Pa)")

# sph-post surface's series: a surface per snapshot at the still water's level.
pvd = PVDReader(FileName=os.path.join(run, "post", "surface", "surface.pvd"))
pvd.UpdatePipelineInformation()
check(list(pvd.TimestepValues) == times, f"surface.pvd: times {list(pvd.TimestepValues)}")
for t in pvd.TimestepValues:
    s = fetch(pvd, t)
    top = s.GetBounds()[5]
    check(s.GetNumberOfCells() > 100 and abs(top - level) < 0.25 * dr,
          f"surface at t = {t:g} s: {s.GetNumberOfCells()} triangles, top at {top:.4f} m (level {level} m)")

if failures:
    print(f"{len(failures)} check(s) failed")
    sys.exit(1)
print("all checks passed")
