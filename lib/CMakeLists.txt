# The design engine, one library per layer (see README.md, "Architecture").
# Each layer links only the layers before it; the runtime (lib/runtime) links nothing.
# A layer's sources are the .cpp files of lib/src/<layer>/ (one per public header).

function(fdi_layer layer)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${layer}/*.cpp)
  fdi_add_library(${layer} SOURCES ${_src} ${ARGN})
endfunction()

configure_file(${PROJECT_SOURCE_DIR}/cmake/version.h.in ${PROJECT_BINARY_DIR}/include/fdi/version.h @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/include/fdi/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fdi)

fdi_layer(core     PUBLIC_DEPS Eigen3::Eigen PRIVATE_DEPS LAPACK::LAPACK)
target_include_directories(fdi_core PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)
fdi_layer(model    PUBLIC_DEPS fdi::core PRIVATE_DEPS tomlplusplus::tomlplusplus)
fdi_layer(analysis PUBLIC_DEPS fdi::model PRIVATE_DEPS LAPACK::LAPACK)

install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/runtime/CMakeLists.txt)
  add_subdirectory(runtime)
endif()
