# Runtime step of a vehicle-like bank against a fixed-size floor kernel; --soak runs 10^8 steps.
add_executable(runtime_benchmark runtime_benchmark.cpp)
target_link_libraries(runtime_benchmark PRIVATE fdi::runtime benchmark::benchmark)
fdi_set_warnings(runtime_benchmark)
