# One Google Benchmark program per *_bench.cpp; each also runs once as a ctest smoke test. Most
# measure the renderer alone; <name>_libraries lists what a benchmark links instead.
set(haptic_bench_libraries superz::sim)
set(cast_bench_libraries superz::sim)
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source ${benches})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  if(NOT DEFINED ${name}_libraries)
    set(${name}_libraries superz::render superz::geometry)
  endif()
  target_link_libraries(${name} PRIVATE ${${name}_libraries} benchmark::benchmark superz_warnings)
  # Scenes and trajectories are read from the source tree.
  target_compile_definitions(${name} PRIVATE SUPERZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  if(SUPERZ_BUILD_TESTS)
    add_test(NAME ${name}_smoke COMMAND ${name} --benchmark_min_time=0 --superz_smoke)
  endif()
endforeach()

# The peer comparison (bench/peers/vtk_peer.py) on a tiny scene; skipped without a Python that
# imports vtk or without xvfb-run, so CI does not depend on them.
if(SUPERZ_BUILD_TESTS)
  add_test(NAME peers_vtk_smoke
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/peers/smoke_test.sh $<TARGET_FILE:superz>
                   ${PROJECT_SOURCE_DIR}/scenes/solids.toml)
  set_tests_properties(peers_vtk_smoke PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
