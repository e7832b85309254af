# libFuzzer targets (clang; configured with -DTETFLOW_FUZZ=ON, which builds
# the modules with -fsanitize=fuzzer-no-link,address,undefined).  Each runs
# briefly as a ctest test on a copy of its corpus in corpus/.
foreach (target IN ITEMS FuzzOFFReader FuzzTetGenReader FuzzPreprocessRender)
  add_executable(${target} ${target}.cxx)
  target_link_libraries(${target} PRIVATE TetFlow::Filters TetFlow::Rendering VTK::CommonCore
    VTK::CommonDataModel VTK::RenderingCore VTK::RenderingVolume)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach ()

set(TETFLOW_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs in the tests")
foreach (pair IN ITEMS "FuzzOFFReader;off" "FuzzTetGenReader;tetgen" "FuzzPreprocessRender;mesh")
  list(GET pair 0 target)
  list(GET pair 1 corpus)
  add_test(NAME Fuzz.${target}
    COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
      sh -c "rm -rf work && cp -r '${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus}' work && exec '$<TARGET_FILE:${target}>' -max_total_time=${TETFLOW_FUZZ_SECONDS} -rss_limit_mb=2048 -timeout=20 -print_final_stats=1 work"
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/${target}-run")
  file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/${target}-run")
  set_tests_properties(Fuzz.${target} PROPERTIES TIMEOUT 300)
endforeach ()
