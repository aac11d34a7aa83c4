# Runs `casmf reproduce --only NAME --out DIR` and reads its outputs back (check_report.py).
execute_process(COMMAND ${CMD} reproduce --only ${ONLY} --out ${DIR} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "casmf reproduce --only ${ONLY} exited with ${rc}")
endif()
execute_process(COMMAND /usr/bin/python3 ${SRC}/check_report.py ${DIR} reproduce.csv
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "check_report.py failed on ${DIR}")
endif()
