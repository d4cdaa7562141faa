# bench/nullspace: left nullspace basis and exact fault detection synthesis for n = 10..200 as
# ratios to one SVD of the (n+p) x (n+m) system matrix, measured in the same run, with the
# fitted growth exponents; all achievable signatures of the vehicle and of a random model with
# 10 faults. See README.md.
add_executable(nullspace_benchmark nullspace_benchmark.cpp)
target_link_libraries(nullspace_benchmark PRIVATE fdi::synthesis fdi::nullspace fdi::model)
target_include_directories(nullspace_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/tests/support ${PROJECT_SOURCE_DIR}/bench/analysis)
target_compile_definitions(nullspace_benchmark PRIVATE FDI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
fdi_set_warnings(nullspace_benchmark)
