# The design engine, one library per layer (see README.md, "Architecture").
# Each layer links only the layers before it; the runtime (lib/runtime) links nothing of the
# engine (only fdi::error, the header-only input-error type that core links too).
# Every layer's headers lie under lib/include, so the compiler would accept any include: the
# layering check (ctest -L layers, scripts/check_layers.py) is the enforcement. It fails when a
# layer includes a header of a layer or library it does not link, links a library it does not
# use, or calls another layer's detail:: code.
# A layer's sources are the .cpp files of lib/src/<layer>/ (one per public header).

# A layer without sources yet is skipped (and so are the layers that need it).
function(fdi_layer layer)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${layer}/*.cpp)
  if(NOT _src)
    return()
  endif()
  cmake_parse_arguments(L "" "" "PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  foreach(dep IN LISTS L_PUBLIC_DEPS L_PRIVATE_DEPS)
    if(dep MATCHES "^fdi::" AND NOT TARGET ${dep})
      message(STATUS "fdi: layer ${layer} skipped (needs ${dep})")
      return()
    endif()
  endforeach()
  fdi_add_library(${layer} SOURCES ${_src} ${ARGN})
endfunction()

configure_file(${PROJECT_SOURCE_DIR}/cmake/version.h.in ${PROJECT_BINARY_DIR}/include/fdi/version.h @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/include/fdi/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fdi)

# The one input-error type, header-only (lib/runtime/error): below core and the runtime both.
add_subdirectory(runtime/error)
fdi_layer(core     PUBLIC_DEPS Eigen3::Eigen fdi::error PRIVATE_DEPS LAPACK::LAPACK)
target_include_directories(fdi_core PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)
# The one instantiation of the Eigen decompositions and kernels (fdi/core/eigen_instances.h): a
# translation unit of its own beside the batches (~55 s of CPU, the longest of core).
set_source_files_properties(src/core/eigen_instances.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
fdi_layer(model    PUBLIC_DEPS fdi::core PRIVATE_DEPS tomlplusplus::tomlplusplus)
fdi_layer(analysis PUBLIC_DEPS fdi::model)  # LAPACK through core's wrappers (fdi/core/lapack.h)

# The runtime first: it links nothing of the engine, and evaluation uses it.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/runtime/CMakeLists.txt)
  add_subdirectory(runtime)
endif()

# Parameter estimation (Isermann 2005; the IAR winding-process paper): below synthesis, on the model layer.
fdi_layer(estimation PUBLIC_DEPS fdi::analysis fdi::runtime)  # runtime: the estimator the diagnosis runs
# Structural analysis (Dulmage-Mendelsohn, MSO sets) on SuiteSparse.
fdi_layer(structure  PUBLIC_DEPS fdi::model PRIVATE_DEPS SuiteSparse::CXSparse)
fdi_layer(nullspace  PUBLIC_DEPS fdi::analysis)
fdi_layer(synthesis  PUBLIC_DEPS fdi::analysis fdi::solvers)
if(TARGET fdi_synthesis AND TARGET fdi::nullspace)
  target_link_libraries(fdi_synthesis PUBLIC fdi::nullspace)
endif()
# NLopt is selection's own dependency (DIRECT-L + BOBYQA of the robustness margin, BOBYQA of the
# generator tuning); solvers/ does not use it.
fdi_layer(selection  PUBLIC_DEPS fdi::synthesis PRIVATE_DEPS NLopt::nlopt Threads::Threads)
fdi_layer(export     PUBLIC_DEPS fdi::synthesis fdi::selection fdi::runtime)
fdi_layer(evaluation PUBLIC_DEPS fdi::export fdi::runtime PRIVATE_DEPS Threads::Threads)
fdi_layer(arr        PUBLIC_DEPS fdi::analysis fdi::estimation fdi::runtime)  # runtime: the "arr" section it exports

install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
