# One Google Benchmark program per *_bench.cpp; each also runs once as a ctest smoke test.
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source ${benches})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  # The benchmarks measure the renderer alone.
  target_link_libraries(${name} PRIVATE superz::render superz::geometry benchmark::benchmark
                        superz_warnings)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  if(SUPERZ_BUILD_TESTS)
    add_test(NAME ${name}_smoke COMMAND ${name} --benchmark_min_time=0 --superz_smoke)
  endif()
endforeach()
