# The C++ example is built with the project so that CI compiles it.
add_executable(tetflow_mapper_example Cxx/MapperExample.cxx)
target_link_libraries(tetflow_mapper_example PRIVATE TetFlow::Rendering TetFlow::Filters
  VTK::IOLegacy VTK::IOImage VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::InteractionStyle)
vtk_module_autoinit(TARGETS tetflow_mapper_example MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2
  VTK::InteractionStyle)
