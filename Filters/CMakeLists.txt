set(classes
  vtkTetrahedralMeshPreprocessor)

vtk_module_add_module(TetFlow::Filters
  CLASSES ${classes})
