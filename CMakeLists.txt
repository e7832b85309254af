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
