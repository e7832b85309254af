set(classes
  vtkCentroidVisibilitySort
  vtkCircumsphereVisibilitySort
  vtkCompositionNetworkImageFilter
  vtkCompositionNetworkPass
  vtkCompositionNetworkVolumeMapper
  vtkPCompositionNetworkImageFilter
  vtkTetFlowVisibilitySort
  vtkTopologicalVisibilitySort)

# Internal kernels on flat arrays (not wrapped, not installed).
set(private_sources
  tetflowFragmentBatch.cxx
  tetflowPreparedMesh.cxx
  tetflowProjectedTetrahedraRasterizer.cxx
  tetflowScanConversion.cxx
  tetflowTransferFunction.cxx
  tetflowVolumeRenderEngine.cxx)
set(private_headers
  tetflowFragmentBatch.h
  tetflowPreparedMesh.h
  tetflowProjectedTetrahedraRasterizer.h
  tetflowRadixSort.h
  tetflowRaySegmentIntegral.h
  tetflowScanConversion.h
  tetflowScanSetup.h
  tetflowSIMD.h
  tetflowTransferFunction.h
  tetflowVolumeRenderEngine.h)

vtk_module_add_module(TetFlow::Rendering
  CLASSES ${classes}
  SOURCES ${private_sources}
  PRIVATE_HEADERS ${private_headers})

# The per-pixel kernels never look at errno, and the library's own functions
# are not interposed: let the compiler inline sqrt/floor and our calls.
if (CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  vtk_module_compile_options(TetFlow::Rendering PRIVATE -fno-math-errno -fno-semantic-interposition)
endif ()

# The scalar and AVX2 kernels of the scan conversion and of its set-up give
# the same bits only if both fuse the same multiplies and adds: those the
# code fuses itself (std::fma, _mm256_fmadd_ps), no others.
if (CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(tetflowScanConversion.cxx tetflowProjectedTetrahedraRasterizer.cxx
    PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-Wno-psabi")
endif ()
