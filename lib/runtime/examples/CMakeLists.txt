# Plain C programs using the C ABI (fdi_runtime.h).
add_executable(fdi_runtime_example run_csv.c)
set_target_properties(fdi_runtime_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(fdi_runtime_example PRIVATE fdi::runtime)
fdi_set_warnings(fdi_runtime_example)
