# fdi replay DESIGN LOG --json -o CSV with stdout kept in JSON (tests/cli/combined_replay.cmake):
#   cmake -DFDI=fdi -DDESIGN=d.json -DLOG=l.csv -DJSON=out.json -DCSV=out.csv -P replay_to_files.cmake
file(REMOVE "${JSON}" "${CSV}")
execute_process(COMMAND "${FDI}" replay "${DESIGN}" "${LOG}" --json -o "${CSV}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS "${CSV}")
  message(FATAL_ERROR "fdi replay ${DESIGN} ${LOG}: status ${rc}\n${out}\n${err}")
endif()
file(WRITE "${JSON}" "${out}")
