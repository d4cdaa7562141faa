# The fdi command-line tool: one source file per subcommand.
file(GLOB FDI_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(FDI_CLI_SOURCES)
  add_executable(fdi ${FDI_CLI_SOURCES})
  target_link_libraries(fdi PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
  # Every layer that exists (a layer without sources yet is not a target).
  foreach(layer IN ITEMS core model analysis estimation structure nullspace synthesis selection export evaluation arr runtime)
    if(TARGET fdi::${layer})
      target_link_libraries(fdi PRIVATE fdi::${layer})
    endif()
  endforeach()
  fdi_set_warnings(fdi)
  install(TARGETS fdi EXPORT fdiTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
