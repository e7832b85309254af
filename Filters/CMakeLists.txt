set(classes
  vtkCGALDelaunayTetrahedralizer
  vtkDelaunayCheck
  vtkObjectSpacePartitioner
  vtkOFFTetrahedraReader
  vtkTetGenMeshReader
  vtkTetGenTetrahedralizer
  vtkTetrahedralMeshPreprocessor)

# Internal helpers (not wrapped, not installed).
set(private_headers
  tetflowAvailableMemory.h
  tetflowCellTypeFacts.h
  tetflowTextParser.h)

vtk_module_add_module(TetFlow::Filters
  CLASSES ${classes}
  PRIVATE_HEADERS ${private_headers})

# Meshing libraries: TetGen (Debian's libtet, no CMake config) and CGAL.
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
find_library(TETGEN_LIBRARY tet REQUIRED)
find_package(CGAL CONFIG REQUIRED)
vtk_module_include(TetFlow::Filters PRIVATE "${TETGEN_INCLUDE_DIR}")
vtk_module_link(TetFlow::Filters PRIVATE "${TETGEN_LIBRARY}" CGAL::CGAL)
