# Selection batch: all 67 vehicle candidates (design + gamma over the box), 1 vs 2 threads, the
# speed-up measured in the same run; the results of the two are checked to be identical.
add_executable(selection_benchmark selection_benchmark.cpp)
target_link_libraries(selection_benchmark PRIVATE fdi::selection benchmark::benchmark)
target_compile_definitions(selection_benchmark PRIVATE FDI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
fdi_set_warnings(selection_benchmark)

# The batch on a generated problem (generate_problem.cpp; the target is defined by tests/cli when the
# tests are built): per-candidate costs, fdi select over threads and MPI ranks, the projection to 64 cores.
if(NOT TARGET fdi_generate_problem)
  add_executable(fdi_generate_problem generate_problem.cpp)
  fdi_set_warnings(fdi_generate_problem)
endif()
add_executable(batch_scaling_benchmark batch_scaling_benchmark.cpp)
target_link_libraries(batch_scaling_benchmark PRIVATE fdi::selection)
target_compile_definitions(batch_scaling_benchmark PRIVATE
  FDI_GENERATOR="$<TARGET_FILE:fdi_generate_problem>" FDI_EXECUTABLE="$<TARGET_FILE:fdi>"
  FDI_BENCH_MPI=$<BOOL:${FDI_MPI}> FDI_MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(batch_scaling_benchmark fdi_generate_problem)  # and fdi: build it too (README)
fdi_set_warnings(batch_scaling_benchmark)
