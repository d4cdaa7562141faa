# The design engine, one library per layer (see README.md, "Architecture").
# Each layer links only the layers before it; the runtime (lib/runtime) links nothing.

fdi_add_library(core
  SOURCES src/core/lapack.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS LAPACK::LAPACK)

fdi_add_library(model
  SOURCES src/model/state_space.cpp
  PUBLIC_DEPS fdi::core)

install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/runtime/CMakeLists.txt)
  add_subdirectory(runtime)
endif()
