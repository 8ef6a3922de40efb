# Google Benchmark programs (not run by ctest); bench/README.md has the commands and figures.
foreach(suite analyzer generator store pipeline)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
