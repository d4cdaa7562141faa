# The installed package: `cmake --install` into a scratch prefix, then a small project outside
# this tree that does find_package(fdi) and links fdi::synthesis and fdi::runtime builds and runs.
# Needs the whole build (the test installs what was built), so it runs under ctest only.
add_test(NAME install.find_package_consumer
         COMMAND ${CMAKE_COMMAND}
                 -DFDI_BINARY_DIR=${PROJECT_BINARY_DIR}
                 -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
                 -DMODEL=${PROJECT_SOURCE_DIR}/designs/vehicle/model.toml
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
                 -DSANITIZE=${FDI_SANITIZE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(install.find_package_consumer PROPERTIES LABELS install TIMEOUT 600)
