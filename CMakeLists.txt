cmake_minimum_required(VERSION 3.16)
project(TetFlow VERSION 0.1.0 LANGUAGES C CXX)

# TetFlow: projected-tetrahedra volume rendering on composition networks
# (Wittenbrink 1998), as VTK external modules with Python wrapping.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()

option(BUILD_SHARED_LIBS "Build shared libraries" ON)
include(GNUInstallDirs)
include(CTest)

# The ParaView plugin is a second build of the same modules against
# ParaView's VTK (9.2 in ParaView 5.11): configure a separate build tree with
# -DTETFLOW_PARAVIEW_PLUGIN=ON (./build.sh does, into build/paraview).
option(TETFLOW_PARAVIEW_PLUGIN "Build the ParaView plugin TetFlow instead of the VTK modules" OFF)
if (TETFLOW_PARAVIEW_PLUGIN)
  # Debian 12's python3-paraview conflicts with python3-vtk9 (both own
  # dist-packages/vtkmodules), so it is not installed (./build.sh unpacks it
  # privately for pvbatch); ParaView's CMake package still checks that its
  # Python extension modules exist.  The plugin links none of them: that one
  # check becomes a note, every other message is passed on unchanged.
  function (message mode)
    if (mode STREQUAL "FATAL_ERROR" AND "${ARGN}" MATCHES "dist-packages/(vtkmodules|paraview)/|/bin/pvpython\"")
      if (NOT tetflow_noted_python)
        set(tetflow_noted_python 1 PARENT_SCOPE)
        _message(STATUS "TetFlow: ParaView's Python modules are not installed (the plugin needs none)")
      endif ()
      return ()
    endif ()
    _message(${mode} ${ARGN})
  endfunction ()
  find_package(ParaView 5.11 REQUIRED)
  # ParaView's module hierarchy files (wrapping needs them) ship in
  # python3-paraview too: point the modules at the unpacked copy.
  set(TETFLOW_PARAVIEW_PYTHON_ROOT "" CACHE PATH "python3-paraview unpacked with dpkg-deb -x")
  if (TETFLOW_PARAVIEW_PYTHON_ROOT)
    get_property(tetflow_imported DIRECTORY PROPERTY IMPORTED_TARGETS)
    foreach (target IN LISTS tetflow_imported)
      get_property(hierarchy TARGET "${target}" PROPERTY INTERFACE_vtk_module_hierarchy)
      if (hierarchy AND NOT EXISTS "${hierarchy}")
        set_property(TARGET "${target}" PROPERTY INTERFACE_vtk_module_hierarchy
          "${TETFLOW_PARAVIEW_PYTHON_ROOT}${hierarchy}")
      endif ()
    endforeach ()
  endif ()
  paraview_plugin_scan(
    PLUGIN_FILES      "${CMAKE_CURRENT_SOURCE_DIR}/ParaViewPlugin/paraview.plugin"
    PROVIDES_PLUGINS  tetflow_plugins
    ENABLE_BY_DEFAULT ON)
  paraview_plugin_build(
    PLUGINS             ${tetflow_plugins}
    RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    LIBRARY_SUBDIRECTORY "paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins"
    AUTOLOAD            ${tetflow_plugins})
  return()
endif ()

# Hardened builds (./build.sh test makes both): TETFLOW_SANITIZE builds
# everything with AddressSanitizer and UndefinedBehaviorSanitizer and runs
# the tests with their runtimes preloaded; TETFLOW_FUZZ (clang) builds the
# libFuzzer targets of Testing/Fuzz and nothing else.
option(TETFLOW_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(TETFLOW_FUZZ "Build the libFuzzer targets (clang) instead of the wrapping and tests" OFF)
if (TETFLOW_SANITIZE OR TETFLOW_FUZZ)
  set(tetflow_sanitizers "address,undefined")
  if (TETFLOW_FUZZ)
    set(tetflow_sanitizers "fuzzer-no-link,address,undefined")
  endif ()
  add_compile_options(-fsanitize=${tetflow_sanitizers} -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif ()

find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel CommonMath CommonTransforms
  FiltersCore FiltersExtraction FiltersGeneral FiltersGeometry FiltersSources ParallelCore ParallelMPI
  IOCore IOLegacy IOXML IOExodus IOParallel IOImage
  ImagingCore RenderingCore RenderingVolume RenderingOpenGL2 RenderingVolumeOpenGL2
  WrappingPythonCore Python)

# Debian's VTK carries absolute destinations; external modules must pass
# relative ones (see ../shared/DESIGN.md, platform facts).
set(tetflow_python_destination
  "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages" CACHE STRING
  "Where the tetflow Python package is installed, relative to the prefix")
if (CMAKE_INSTALL_PREFIX STREQUAL "/usr/local")
  # Debian's /usr/bin/python3 searches /usr/local/lib/python3.X/dist-packages.
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  set(tetflow_python_destination
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages")
endif ()

vtk_module_find_modules(tetflow_module_files "${CMAKE_CURRENT_SOURCE_DIR}")
vtk_module_scan(
  MODULE_FILES      ${tetflow_module_files}
  REQUEST_MODULES   TetFlow::Filters TetFlow::Rendering TetFlow::Simulator
  PROVIDES_MODULES  tetflow_modules
  ENABLE_TESTS      OFF)

vtk_module_build(
  MODULES               ${tetflow_modules}
  INSTALL_EXPORT        TetFlow
  ARCHIVE_DESTINATION   "${CMAKE_INSTALL_LIBDIR}"
  HEADERS_DESTINATION   "${CMAKE_INSTALL_INCLUDEDIR}/tetflow"
  CMAKE_DESTINATION     "${CMAKE_INSTALL_LIBDIR}/cmake/tetflow"
  LIBRARY_DESTINATION   "${CMAKE_INSTALL_LIBDIR}"
  RUNTIME_DESTINATION   "${CMAKE_INSTALL_BINDIR}"
  VERSION               "${PROJECT_VERSION}"
  SOVERSION             "1")

if (TETFLOW_FUZZ)
  enable_testing()
  add_subdirectory(Testing/Fuzz)
  return()
endif ()

vtk_module_wrap_python(
  MODULES               ${tetflow_modules}
  TARGET                TetFlow::Python
  INSTALL_EXPORT        TetFlowPython
  PYTHON_PACKAGE        "tetflow"
  MODULE_DESTINATION    "${tetflow_python_destination}"
  CMAKE_DESTINATION     "${CMAKE_INSTALL_LIBDIR}/cmake/tetflow"
  LIBRARY_DESTINATION   "${CMAKE_INSTALL_LIBDIR}"
  BUILD_STATIC          OFF
  INSTALL_HEADERS       OFF)

add_subdirectory(Wrapping/Python)
add_subdirectory(Examples)
if (BUILD_TESTING)
  add_subdirectory(Testing)
endif ()
