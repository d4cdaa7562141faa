# Bounded MSO enumeration work (issue 18 item 5, MsoOptions::max_work, --max-mso-work): each case
# of hostile_mso_work.py generates a 200-equation structure of redundancy 199 in a scratch
# directory of its own; the enumeration stops on the work limit within 20 s (x FDI_TEST_TIME_SCALE
# under FDI_SANITIZE), with the message
# on stderr and mso_work in --json; a non-positive or non-numeric --max-mso-work exits 2.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  foreach(_case default small complete bad_zero bad_negative bad_text)
    add_test(NAME cli_hostile_mso_work_${_case}
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/hostile_mso_work.py $<TARGET_FILE:fdi>
              ${_out}/hostile_mso_work/${_case} ${_case})
    set_tests_properties(cli_hostile_mso_work_${_case} PROPERTIES LABELS cli TIMEOUT 20)
    if(FDI_SANITIZE)  # ASan + UBSan: the same work bound, 5-10x the time (the script scales its bounds)
      set_tests_properties(cli_hostile_mso_work_${_case} PROPERTIES TIMEOUT 600 ENVIRONMENT FDI_TEST_TIME_SCALE=20)
    endif()
  endforeach()
endif()
