"""Run by TestParaViewPlugin.py inside the ParaView GUI (paraview --script,
under the test's X display): the plugin loaded into the GUI, TetFlowRender
made the way the menu makes it (its input updated first, as after Apply),
shown in the GUI's render view as an image of its RGBA colours, and a
screenshot of that view saved.  Prints one line per check; what a check
finds wrong is printed as FAILED (paraview's own exit status does not say).
The plugin and the output directory come from the environment."""
import os

from paraview import servermanager
import paraview.simple as pvs

out = os.environ["TETFLOW_GUI_OUT"]


def check(ok, message):
    print(("ok: " if ok else "FAILED: ") + message, flush=True)


pvs.LoadPlugin(os.environ["TETFLOW_PARAVIEW_PLUGIN"], remote=False, ns=vars(pvs))
check(hasattr(pvs, "TetFlowRender"), "the GUI loaded the plugin's proxies")
sphere = pvs.Sphere(ThetaResolution=24, PhiResolution=24)
elevation = pvs.Elevation(Input=pvs.TetFlowCGALDelaunay(Input=sphere), LowPoint=[-0.5, 0, 0],
                          HighPoint=[0.5, 0, 0])
elevation.UpdatePipeline()
render = pvs.TetFlowRender(Input=elevation)
check(list(render.Scalars) == ["POINTS", "Elevation"],
      "TetFlowRender's Scalars default to the input's one-component point array (%s)" % list(render.Scalars))
render.Size = [128, 128]
pvs.SetActiveSource(render)
view = pvs.GetActiveViewOrCreate("RenderView")
view.ViewSize = [300, 300]
view.UseColorPaletteForBackground = 0
view.Background = [0, 0, 0]
view.OrientationAxesVisibility = 0
shown = pvs.Show(render, view)
shown.SetRepresentationType("Slice")
pvs.ColorBy(shown, ("POINTS", "RGBA"))
shown.MapScalars = 0
pvs.ResetCamera(view)
pvs.Render(view)
image = servermanager.Fetch(render)
rgba = image.GetPointData().GetArray("RGBA") if image else None
centre = rgba.GetComponent(64 * 128 + 64, 3) if rgba else 0.0
check(centre > 0.05, "the GUI's TetFlowRender rendered the ball (centre alpha %.3f)" % centre)
shot = os.path.join(out, "gui.png")
pvs.SaveScreenshot(shot, view, ImageResolution=[300, 300])
check(os.path.exists(shot), "the GUI's render view saved its screenshot")
print("done", flush=True)
