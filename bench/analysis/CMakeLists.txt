# bench/analysis: H-infinity norm and minimal realization for n = 10, 50, 100, 200 as ratios to
# one dense eigenvalue decomposition (DGEEV) of a 2n x 2n matrix, measured in the same run.
# See README.md.
add_executable(analysis_benchmark analysis_benchmark.cpp)
target_link_libraries(analysis_benchmark PRIVATE fdi::analysis)
target_include_directories(analysis_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
fdi_set_warnings(analysis_benchmark)
