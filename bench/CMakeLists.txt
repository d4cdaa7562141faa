# Benchmarks (Google Benchmark). Each reports its speed as a ratio to a reference measured in
# the same run (a floor kernel, a dense factorisation, a peer solver); none asserts a time.
file(GLOB _fdi_bench_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS _fdi_bench_dirs)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
