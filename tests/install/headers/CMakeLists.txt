# Every installed superz header compiled alone, as a consumer would include it: one translation
# unit `#include <superz/...>` per header, with nothing on the include path but the installed
# package's include/ and what its targets bring (the dependencies'). Built by tests/install/check.sh.
cmake_minimum_required(VERSION 3.25)
project(superz_header_check LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(superz REQUIRED)
get_target_property(include_dirs superz::base INTERFACE_INCLUDE_DIRECTORIES)
list(GET include_dirs 0 include_dir)
file(GLOB_RECURSE headers RELATIVE ${include_dir} ${include_dir}/superz/*.h)
if(NOT headers)
  message(FATAL_ERROR "no superz headers under ${include_dir}")
endif()
set(units)
foreach(header ${headers})
  string(MAKE_C_IDENTIFIER ${header} name)
  set(unit ${CMAKE_CURRENT_BINARY_DIR}/units/${name}.cpp)
  file(CONFIGURE OUTPUT ${unit} CONTENT "#include <${header}>\n")
  list(APPEND units ${unit})
endforeach()
list(LENGTH headers count)
message(STATUS "superz header check: ${count} headers under ${include_dir}")
add_library(superz_headers OBJECT ${units})
# superz::sim brings every library (and so every dependency) but OSMesa's, which no header uses.
target_link_libraries(superz_headers PRIVATE superz::sim)
