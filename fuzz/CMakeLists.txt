# libFuzzer harnesses of the readers (issue 18 item 6): one executable per reader. FDI_FUZZ=ON
# with clang (cmake/FdiTargets.cmake instruments every source with -fsanitize=fuzzer-no-link);
# with FDI_SANITIZE=ON under ASan + UBSan as well. scripts/fuzz.sh configures, builds and runs them
# over the seed corpus in fuzz/corpus/<name>/; CI (scripts/test.sh) runs it.
#
# The harnesses do not link the layers whole: the scenario and engine-design readers sit in
# evaluation and export, whose layers pull the whole engine (~700 s of CPU to compile under the
# sanitizers, more than CI's budget). fdi_fuzz_readers compiles the readers' sources and what they
# reach (the link closure of the 8 harnesses, read from a linker map: `-Wl,-Map`), ~35 files, at
# -O1. A reader that comes to need another source fails to link here, naming the symbol: add its
# file to the list of its layer.
set(_fdi_fuzz_closure
  core:text_format,atomic_file,lapack,eigen_instances,name_rule
  model:csv,expression,expression_matrix,log_file,model_file,parameters,sha256,state_space,toml_document,transfer_function
  analysis:discretize,poles,standardize
  estimation:armax,estimation_spec,redundant_sets,regression,signature_table
  structure:model_structure,structural_model,structure_file
  evaluation:scenario
  export:design_file
  runtime:arr_unit,design,estimator,json,load_design,name_rule,number_text,write_design)
set(_fdi_fuzz_sources)
foreach(_entry IN LISTS _fdi_fuzz_closure)
  string(REPLACE ":" ";" _pair "${_entry}")
  list(GET _pair 0 _layer)
  list(GET _pair 1 _files)
  string(REPLACE "," ";" _files "${_files}")
  foreach(_f IN LISTS _files)
    if(_layer STREQUAL "runtime")
      set(_src ${PROJECT_SOURCE_DIR}/lib/runtime/src/${_f}.cpp)
    else()
      # A unity translation unit per engine layer and batch (FDI_UNITY_BUILD's batches of 8, in
      # file order: the names they hold are unique there); the runtime's sources are never merged
      # (docs/architecture.md, Build).
      set(_src ${PROJECT_SOURCE_DIR}/lib/src/${_layer}/${_f}.cpp)
      file(GLOB _layer_src ${PROJECT_SOURCE_DIR}/lib/src/${_layer}/*.cpp)
      list(SORT _layer_src)
      list(FIND _layer_src ${_src} _index)
      math(EXPR _batch "${_index} / ${FDI_UNITY_BATCH_SIZE}")
      set_source_files_properties(${_src} PROPERTIES UNITY_GROUP ${_layer}_${_batch})
    endif()
    list(APPEND _fdi_fuzz_sources ${_src})
  endforeach()
endforeach()

add_library(fdi_fuzz_readers STATIC ${_fdi_fuzz_sources})
set_target_properties(fdi_fuzz_readers PROPERTIES UNITY_BUILD ON UNITY_BUILD_MODE GROUP)
target_include_directories(fdi_fuzz_readers PUBLIC
  ${PROJECT_SOURCE_DIR}/lib/include ${PROJECT_BINARY_DIR}/include ${PROJECT_SOURCE_DIR}/lib/runtime/include)
target_link_libraries(fdi_fuzz_readers PUBLIC Eigen3::Eigen fdi::error
  PRIVATE LAPACK::LAPACK tomlplusplus::tomlplusplus SuiteSparse::CXSparse)
# -O1 (after the build type's -O2): a third less compile time, the usual level for fuzzing.
target_compile_options(fdi_fuzz_readers PRIVATE -O1)
fdi_set_warnings(fdi_fuzz_readers)
# The one instantiation of Eigen's decompositions and kernels (fdi/core/eigen_instances.h) is
# library code, not a reader: uninstrumented (-fno-sanitize=all also drops the coverage) it
# compiles in a third of the time, ~30 s of CPU. FDI_FUZZ_EIGEN_OBJECT names that object already
# compiled by the main build of the same tree (GCC, same libstdc++ ABI; scripts/test.sh passes
# build/'s): then it is linked, not compiled again.
set(FDI_FUZZ_EIGEN_OBJECT "" CACHE FILEPATH "eigen_instances.cpp.o of a build of this tree, linked instead of compiled (scripts/test.sh)")
set(_eigen_src ${PROJECT_SOURCE_DIR}/lib/src/core/eigen_instances.cpp)
if(FDI_FUZZ_EIGEN_OBJECT)
  if(NOT EXISTS "${FDI_FUZZ_EIGEN_OBJECT}")
    message(FATAL_ERROR "FDI_FUZZ_EIGEN_OBJECT: ${FDI_FUZZ_EIGEN_OBJECT} does not exist")
  endif()
  set_source_files_properties(${_eigen_src} PROPERTIES HEADER_FILE_ONLY ON)
  target_sources(fdi_fuzz_readers PRIVATE ${FDI_FUZZ_EIGEN_OBJECT})
else()
  set_source_files_properties(${_eigen_src} PROPERTIES
    COMPILE_OPTIONS "-fno-sanitize=all" UNITY_GROUP "" SKIP_UNITY_BUILD_INCLUSION ON)
endif()

foreach(_name IN ITEMS model expression log scenario estimation structure runtime_design engine_design)
  add_executable(fuzz_${_name} fuzz_${_name}.cpp)
  target_link_libraries(fuzz_${_name} PRIVATE fdi_fuzz_readers)
  target_compile_options(fuzz_${_name} PRIVATE -O1 -fsanitize=fuzzer)
  target_link_options(fuzz_${_name} PRIVATE -fsanitize=fuzzer)
  fdi_set_warnings(fuzz_${_name})
endforeach()
