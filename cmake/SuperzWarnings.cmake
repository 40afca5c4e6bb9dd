# Compiler warnings and build flavours, applied through one INTERFACE target.
add_library(superz_warnings INTERFACE)
# -Wno-missing-field-initializers: designated initializers that leave members at their defaults
# are how parameter structs are meant to be used.
# GCC only: -Wshadow=local (Clang has no local-only form); -Wno-restrict, as GCC 12 reports
# `"literal" + std::string` falsely (GCC bug 105329).
target_compile_options(superz_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local>
                       -Wno-unused-parameter -Wno-missing-field-initializers
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
if(SUPERZ_WARNINGS_AS_ERRORS)
  target_compile_options(superz_warnings INTERFACE -Werror)
endif()
if(SUPERZ_NATIVE)
  target_compile_options(superz_warnings INTERFACE -march=native)
endif()
# Undefined behaviour halts like an address error does, so that no test or fuzz run passes over
# it. A fuzz build also instruments every superz file for libFuzzer's coverage (the targets
# themselves link libFuzzer), so that one build serves the sanitized tests and the fuzzers.
if(SUPERZ_SANITIZE OR SUPERZ_FUZZ)
  target_compile_options(superz_warnings INTERFACE -fsanitize=address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(superz_warnings INTERFACE -fsanitize=address,undefined
                      -fno-sanitize-recover=undefined)
endif()
if(SUPERZ_FUZZ)
  target_compile_options(superz_warnings INTERFACE -fsanitize=fuzzer-no-link)
endif()

# superz_add_library(NAME) collects this folder's *.cpp and internal/*.cpp into superz_NAME with
# alias superz::NAME (exported as superz::NAME). Its public headers are included as
# "superz/<folder>/<name>.h": from the repository root in the build, from the installed include/
# by a consumer; internal/ is neither installed nor included from outside the library. The
# warnings are the build's own and never reach a consumer.
function(superz_add_library name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cpp)
  list(FILTER sources EXCLUDE REGEX "(_osmesa|_no_osmesa|_glfw|_no_glfw|main)\\.cpp$")
  add_library(superz_${name} STATIC ${sources})
  add_library(superz::${name} ALIAS superz_${name})
  set_target_properties(superz_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(superz_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(superz_${name} PRIVATE $<BUILD_INTERFACE:superz_warnings>)
endfunction()

# superz_add_optional_sources(TARGET SUFFIX ENABLED): FOLDER/*_SUFFIX.cpp when ENABLED, else the
# stubs FOLDER/*_no_SUFFIX.cpp that throw NotCompiledError.
function(superz_add_optional_sources target suffix enabled)
  if(enabled)
    file(GLOB chosen CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_${suffix}.cpp)
    list(FILTER chosen EXCLUDE REGEX "_no_${suffix}\\.cpp$")
  else()
    file(GLOB chosen CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_no_${suffix}.cpp)
  endif()
  target_sources(${target} PRIVATE ${chosen})
endfunction()

# superz_add_tests(LIBS...): one GoogleTest executable per *_test.cpp in this folder.
function(superz_add_tests)
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  foreach(source ${tests})
    get_filename_component(name ${source} NAME_WE)
    get_filename_component(folder ${CMAKE_CURRENT_SOURCE_DIR} NAME)
    set(target ${folder}_${name})
    add_executable(${target} ${source})
    target_link_libraries(${target} PRIVATE ${ARGN} GTest::gmock GTest::gtest_main superz_warnings)
    target_compile_definitions(${target} PRIVATE
      SUPERZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SUPERZ_BINARY_DIR="${PROJECT_BINARY_DIR}")
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60
      PROPERTIES ENVIRONMENT "SUPERZ_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
endfunction()
