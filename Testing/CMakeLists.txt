# Tests run against the build tree: the wrapped modules and the pure-Python
# package are both under ${tetflow_python_destination} there.
set(TETFLOW_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "The shared datasets")
# The ParaView plugin's build (./build.sh makes it in build/paraview) and
# ParaView's Python modules (unpacked from python3-paraview).
set(TETFLOW_PARAVIEW_PLUGIN_FILE "${CMAKE_BINARY_DIR}/paraview/lib/paraview-5.11/plugins/TetFlow/TetFlow.so"
  CACHE FILEPATH "The TetFlow ParaView plugin for the tests")
set(TETFLOW_PARAVIEW_PYTHON "${CMAKE_BINARY_DIR}/paraview-python/usr/lib/python3/dist-packages"
  CACHE PATH "ParaView's Python modules for the tests")
set(tetflow_test_env
  "PYTHONPATH=${CMAKE_BINARY_DIR}/${tetflow_python_destination}:${CMAKE_CURRENT_SOURCE_DIR}/Python"
  "LD_LIBRARY_PATH=${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}"
  "TETFLOW_DATA=${TETFLOW_DATA_DIR}"
  "TETFLOW_BASELINE=${CMAKE_CURRENT_SOURCE_DIR}/Data/Baseline"
  "TETFLOW_PARAVIEW_PLUGIN=${TETFLOW_PARAVIEW_PLUGIN_FILE}"
  "TETFLOW_PARAVIEW_PYTHON=${TETFLOW_PARAVIEW_PYTHON}")

# The sanitizer build: /usr/bin/python3 is not instrumented, so the
# sanitizers' runtimes are preloaded into it; leaks are not checked (the
# interpreter's own would drown ours), every other report fails the test.
if (TETFLOW_SANITIZE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
    OUTPUT_VARIABLE tetflow_libasan OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so
    OUTPUT_VARIABLE tetflow_libubsan OUTPUT_STRIP_TRAILING_WHITESPACE)
  get_filename_component(tetflow_libasan "${tetflow_libasan}" REALPATH)
  get_filename_component(tetflow_libubsan "${tetflow_libubsan}" REALPATH)
  list(APPEND tetflow_test_env
    "LD_PRELOAD=${tetflow_libasan}:${tetflow_libubsan}"
    "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:detect_odr_violation=0"
    "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1"
    "TETFLOW_SANITIZER_RUN=1")
endif ()

function (tetflow_python_test name script)
  add_test(NAME ${name} COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/Python/${script}" ${ARGN})
  # (Exit code 77: the test reports itself skipped, e.g. the AVX2 comparisons
  # on a processor without AVX2.)
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${tetflow_test_env}" TIMEOUT 900 SKIP_RETURN_CODE 77)
endfunction ()

tetflow_python_test(Python.Readers TestReaders.py)
tetflow_python_test(Python.AnalyticTetrahedron TestAnalyticTetrahedron.py)
tetflow_python_test(Python.CommandLine TestCommandLine.py)
tetflow_python_test(Python.VisibilitySorts TestVisibilitySorts.py)
tetflow_python_test(Python.AccuracySPX TestAccuracyVsRayCaster.py spx)
tetflow_python_test(Python.AccuracyBluntFin TestAccuracyVsRayCaster.py bluntfin)
tetflow_python_test(Python.AccuracyCombustion TestAccuracyVsRayCaster.py comb)
tetflow_python_test(Python.AccuracyOxygenPost TestAccuracyVsRayCaster.py post)
tetflow_python_test(Python.AccuracyIronProtein TestAccuracyVsRayCaster.py ironprot)
tetflow_python_test(Python.MapperBaseline TestMapperBaseline.py)
tetflow_python_test(Python.ImageFilterBaseline TestImageFilterBaseline.py)
tetflow_python_test(Python.NearPlaneAndCells TestNearPlaneAndCells.py)
tetflow_python_test(Python.SortCycles TestSortCycles.py)
tetflow_python_test(Python.EdgeOnFaces TestEdgeOnFaces.py)
tetflow_python_test(Python.Partition TestPartition.py)
tetflow_python_test(Python.Estimate TestEstimate.py)
tetflow_python_test(Python.Layers TestLayers.py)
tetflow_python_test(Python.CompositionNetwork TestCompositionNetwork.py)
tetflow_python_test(Python.LayerOrder TestLayerOrder.py)
tetflow_python_test(Python.CompositionNetworkPass TestCompositionNetworkPass.py)
tetflow_python_test(Python.Meshing TestMeshing.py)
tetflow_python_test(Python.DemoScene TestDemoScene.py)
tetflow_python_test(Python.ParaViewPlugin TestParaViewPlugin.py)
tetflow_python_test(Python.MPI TestMPI.py)
tetflow_python_test(Python.HostileInput TestHostileInput.py)
tetflow_python_test(Python.ExampleSurfacesAndVolume TestSurfacesAndVolumeExample.py)
tetflow_python_test(Python.ScalarAndVectorPaths TestScalarAndVectorPaths.py)
tetflow_python_test(Python.RendererInvarianceSPX TestRendererInvariance.py spx)
tetflow_python_test(Python.RendererInvarianceOxygenPost TestRendererInvariance.py post)
tetflow_python_test(Python.ReusedView TestReusedView.py)

# C++ unit test of the header-only ray-segment kernels.
add_executable(TestRaySegmentIntegral Cxx/TestRaySegmentIntegral.cxx)
target_include_directories(TestRaySegmentIntegral PRIVATE "${CMAKE_SOURCE_DIR}/Rendering")
add_test(NAME Cxx.RaySegmentIntegral COMMAND TestRaySegmentIntegral)

# C++ unit test of the fragment batch's kernels against the double integral.
add_executable(TestFragmentBatch Cxx/TestFragmentBatch.cxx)
target_include_directories(TestFragmentBatch PRIVATE "${CMAKE_SOURCE_DIR}/Rendering")
target_link_libraries(TestFragmentBatch PRIVATE TetFlow::Rendering VTK::RenderingCore)
add_test(NAME Cxx.FragmentBatch COMMAND TestFragmentBatch)
set_tests_properties(Cxx.FragmentBatch PROPERTIES SKIP_RETURN_CODE 77)

# C++ unit test of the piecewise-linear transfer function against VTK's.
add_executable(TestTransferFunction Cxx/TestTransferFunction.cxx)
target_include_directories(TestTransferFunction PRIVATE "${CMAKE_SOURCE_DIR}/Rendering")
target_link_libraries(TestTransferFunction PRIVATE TetFlow::Rendering VTK::RenderingCore)
add_test(NAME Cxx.TransferFunction COMMAND TestTransferFunction)

# C++ unit test of the view-independent face sides the topological sort reads.
add_executable(TestInteriorFaces Cxx/TestInteriorFaces.cxx)
target_include_directories(TestInteriorFaces PRIVATE "${CMAKE_SOURCE_DIR}/Rendering")
target_link_libraries(TestInteriorFaces PRIVATE TetFlow::Rendering VTK::FiltersCore VTK::CommonDataModel)
add_test(NAME Cxx.InteriorFaces COMMAND TestInteriorFaces)

# C++ unit test of the radix sort behind the circumscribing-sphere and
# centroid sorts, against std::stable_sort.
add_executable(TestRadixSort Cxx/TestRadixSort.cxx)
target_include_directories(TestRadixSort PRIVATE "${CMAKE_SOURCE_DIR}/Rendering")
target_link_libraries(TestRadixSort PRIVATE VTK::CommonCore)
add_test(NAME Cxx.RadixSort COMMAND TestRadixSort)
