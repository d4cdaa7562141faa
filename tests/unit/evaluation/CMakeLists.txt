# Evaluation layer: scenarios, simulation, logs, replay through the runtime, thresholds,
# metrics, plots, and the engine-side pipeline on the benchmark plants.
file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(TARGET fdi::evaluation)
  fdi_add_test(evaluation_tests SOURCES ${_src} LIBS fdi::evaluation LABELS unit)
endif()
