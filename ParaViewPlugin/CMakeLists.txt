# The plugin: the same module sources as the VTK build, compiled against
# ParaView's own VTK, with the server-manager proxies of ../plugin.xml.
paraview_add_plugin(TetFlow
  REQUIRED_ON_SERVER
  VERSION "${PROJECT_VERSION}"
  MODULES TetFlow::Filters TetFlow::Rendering TetFlow::Simulator
  MODULE_FILES
    "${PROJECT_SOURCE_DIR}/Filters/vtk.module"
    "${PROJECT_SOURCE_DIR}/Rendering/vtk.module"
    "${PROJECT_SOURCE_DIR}/Simulator/vtk.module"
  MODULE_ARGS LIBRARY_NAME_SUFFIX "pv${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}"
  SERVER_MANAGER_XML "${PROJECT_SOURCE_DIR}/plugin.xml"
  XML_DOCUMENTATION OFF)
