# bench/sdp: the BRL observer family against CSDP (see README.md); run with bench/sdp/run.sh.
add_executable(sdp_brl_benchmark sdp_brl_benchmark.cpp)
target_link_libraries(sdp_brl_benchmark PRIVATE fdi::solvers)
fdi_set_warnings(sdp_brl_benchmark)
