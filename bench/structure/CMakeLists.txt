# Structural analysis: DM decomposition of random sparse structures (10^3..10^5 equations) as a
# ratio to one cs_dmperm call on the same matrix; MSO enumeration time per MSO set for
# redundancy 2..6, against the basic algorithm and one DM of the same model; parsing 10^5
# equations. See README.md.
add_executable(structure_benchmark structure_benchmark.cpp)
target_link_libraries(structure_benchmark PRIVATE fdi::structure SuiteSparse::CXSparse benchmark::benchmark)
fdi_set_warnings(structure_benchmark)
