# Google Benchmark programs (not run by ctest); the docs/ pages have the commands and figures.
add_library(arches_bench_common INTERFACE)
target_include_directories(arches_bench_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common)

foreach(suite analyzer generator store pipeline)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
