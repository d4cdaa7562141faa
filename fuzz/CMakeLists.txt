# libFuzzer harnesses of the readers (issue 18 item 6): one executable per reader, each linking
# only the layer that owns it. FDI_FUZZ=ON with clang (cmake/FdiTargets.cmake instruments every
# library with -fsanitize=fuzzer-no-link); with FDI_SANITIZE=ON under ASan + UBSan as well.
# scripts/fuzz.sh configures, builds and runs them over the seed corpus in fuzz/corpus/<name>/.
set(_fdi_fuzz_harnesses
  model=fdi::model
  expression=fdi::model
  log=fdi::model
  scenario=fdi::evaluation
  estimation=fdi::estimation
  structure=fdi::structure
  runtime_design=fdi::runtime
  engine_design=fdi::export)
foreach(_h IN LISTS _fdi_fuzz_harnesses)
  string(REPLACE "=" ";" _pair "${_h}")
  list(GET _pair 0 _name)
  list(GET _pair 1 _lib)
  add_executable(fuzz_${_name} fuzz_${_name}.cpp)
  target_link_libraries(fuzz_${_name} PRIVATE ${_lib} fdi::core)
  target_compile_options(fuzz_${_name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${_name} PRIVATE -fsanitize=fuzzer)
  fdi_set_warnings(fuzz_${_name})
endforeach()
