set(classes
  vtkCompositionNetworkSimulator
  vtkLayerVisibilityOrder
  vtkMultiPartEXRReader
  vtkMultiPartEXRWriter)

vtk_module_add_module(TetFlow::Simulator
  CLASSES ${classes})

# OpenEXR's C++ library (Debian: libopenexr-dev, CMake config OpenEXR).
find_package(OpenEXR CONFIG REQUIRED)
vtk_module_link(TetFlow::Simulator PRIVATE OpenEXR::OpenEXR)
