# libFuzzer targets (SUPERZ_FUZZ, Clang): one executable per *_fuzz.cpp, into build/fuzz/.
# fuzz/run.sh builds and runs them; fuzz/corpus/NAME/ and fuzz/dict/NAME.dict are their seeds.
add_library(superz_fuzz_input STATIC fuzz_input.cpp)
target_link_libraries(superz_fuzz_input PUBLIC superz::base ZLIB::ZLIB PRIVATE superz_warnings)
target_include_directories(superz_fuzz_input PUBLIC ${PROJECT_SOURCE_DIR})

file(GLOB targets CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(source ${targets})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE superz_fuzz_input superz::app superz_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endforeach()
add_custom_target(superz_fuzzers)
foreach(source ${targets})
  get_filename_component(name ${source} NAME_WE)
  add_dependencies(superz_fuzzers ${name})
endforeach()
