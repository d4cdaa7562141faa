# bench/afd: approximate fault detection (Procedure AFD) for n = 10..100 as a ratio to one SVD of
# the system matrix, measured in the same run (as bench/nullspace). No timing is asserted.
add_executable(afd_benchmark afd_benchmark.cpp)
target_link_libraries(afd_benchmark PRIVATE fdi::synthesis)
target_include_directories(afd_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/tests/support ${PROJECT_SOURCE_DIR}/bench/analysis)
fdi_set_warnings(afd_benchmark)
