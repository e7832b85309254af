# The plugin: the same module sources as the VTK build, compiled against
# ParaView's own VTK (libraries suffixed -pv5.11, so that they never meet the
# VTK build's), with the server-manager proxies of ../plugin.xml.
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

# pvbatch with ParaView's Python modules (python3-paraview, which Debian 12
# cannot install beside python3-vtk9, unpacked privately) and the plugin on
# PV_PLUGIN_PATH (loaded at start-up).  tetflow-pvpython runs scripts the
# same way: Debian's pvpython, unpacked beside python3-vtk9, finds VTK 9.1's
# vtkmodules before ParaView's and crashes; pvbatch does not.
set(tetflow_pv "paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}")
set(tetflow_pv_python "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/tetflow/paraview-python")
set(tetflow_pv_plugins "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/${tetflow_pv}/plugins/TetFlow")
if (TETFLOW_PARAVIEW_PYTHON_ROOT)
  install(DIRECTORY "${TETFLOW_PARAVIEW_PYTHON_ROOT}/usr/lib/python3/dist-packages/"
    DESTINATION "${CMAKE_INSTALL_LIBDIR}/tetflow/paraview-python" USE_SOURCE_PERMISSIONS)
endif ()
foreach (tool IN ITEMS pvbatch pvpython)
  configure_file("${CMAKE_CURRENT_SOURCE_DIR}/tetflow-paraview.in" "${CMAKE_CURRENT_BINARY_DIR}/tetflow-${tool}" @ONLY)
  install(PROGRAMS "${CMAKE_CURRENT_BINARY_DIR}/tetflow-${tool}" DESTINATION "${CMAKE_INSTALL_BINDIR}")
endforeach ()
