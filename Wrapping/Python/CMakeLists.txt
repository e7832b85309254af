# The pure-Python part of the tetflow package (the command line and helpers),
# copied next to the wrapped extension modules in the build tree and installed
# with them.
set(tetflow_python_files
  __init__.py
  cli.py
  demo.py
  io.py
  scene.py
  bench.py
  estimate.py
  isolated_read.py)
foreach (file IN LISTS tetflow_python_files)
  configure_file("tetflow/${file}"
    "${CMAKE_BINARY_DIR}/${tetflow_python_destination}/tetflow/${file}" COPYONLY)
  install(FILES "tetflow/${file}" DESTINATION "${tetflow_python_destination}/tetflow")
endforeach ()
install(PROGRAMS tetflow-command.py DESTINATION "${CMAKE_INSTALL_BINDIR}" RENAME tetflow)
