# Estimation layer: least squares, square-root RLS, ELS, NLMS, state-variable filter, signature
# tables and indicators, redundant sets, the spec file, the diagnosis, and the runtime estimator
# against the library on the same logs.
file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
set(_libs fdi::estimation)
if(TARGET fdi::runtime)
  list(APPEND _libs fdi::runtime)
endif()
fdi_add_test(estimation_tests SOURCES ${_src} LIBS ${_libs} LABELS unit)
