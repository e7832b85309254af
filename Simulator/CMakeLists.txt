set(classes
  vtkLayerVisibilityOrder)

vtk_module_add_module(TetFlow::Simulator
  CLASSES ${classes})
