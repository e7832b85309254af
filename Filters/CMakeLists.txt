set(classes
  vtkObjectSpacePartitioner
  vtkOFFTetrahedraReader
  vtkTetGenMeshReader
  vtkTetrahedralMeshPreprocessor)

# Internal helpers (not wrapped, not installed).
set(private_headers
  tetflowTextParser.h)

vtk_module_add_module(TetFlow::Filters
  CLASSES ${classes}
  PRIVATE_HEADERS ${private_headers})
