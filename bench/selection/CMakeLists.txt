# Selection batch: all 67 vehicle candidates (design + gamma over the box), 1 vs 2 threads, the
# speed-up measured in the same run; the results of the two are checked to be identical.
add_executable(selection_benchmark selection_benchmark.cpp)
target_link_libraries(selection_benchmark PRIVATE fdi::selection benchmark::benchmark)
target_compile_definitions(selection_benchmark PRIVATE FDI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
fdi_set_warnings(selection_benchmark)
