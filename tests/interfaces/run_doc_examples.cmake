# Installs the build into a scratch prefix, then compiles the examples of docs/c-api.md (C) and
# docs/umat.md (Fortran, when FC is set) against the installed header and libraries, runs them
# and checks the output the pages print.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK}/prefix
                OUTPUT_QUIET RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "install failed")
endif()
set(prefix ${WORK}/prefix)
set(libdir ${prefix}/${LIBDIR})

# The first fenced block of `lang` in `page`, written to `out`.
function(extract page lang out)
  file(READ ${page} text)
  string(FIND "${text}" "```${lang}\n" start)
  if(start LESS 0)
    message(FATAL_ERROR "${page}: no ```${lang} block")
  endif()
  string(LENGTH "```${lang}\n" skip)
  math(EXPR start "${start} + ${skip}")
  string(SUBSTRING "${text}" ${start} -1 rest)
  string(FIND "${rest}" "```" stop)
  string(SUBSTRING "${rest}" 0 ${stop} code)
  file(WRITE ${out} "${code}")
endfunction()

function(run_checked expect)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY ${SRC_DIR} RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${ARGN}:\n${out}${err}")
  if(rc)
    message(FATAL_ERROR "failed with ${rc}")
  endif()
  if(expect AND NOT out MATCHES "${expect}")
    message(FATAL_ERROR "expected output matching \"${expect}\"")
  endif()
endfunction()

extract(${SRC_DIR}/docs/c-api.md c ${WORK}/example.c)
run_checked("" ${CC} ${WORK}/example.c -I${prefix}/include -L${libdir} -lcasmf_c
            -Wl,-rpath,${libdir} -lm -o ${WORK}/example_c)
run_checked("p\\* = 1\\.59655e\\+06 Pa, q = 3\\.59036e\\+06 Pa, plastic" ${WORK}/example_c)

run_checked("" ${prefix}/bin/casmf_umat_props ${SRC_DIR}/data/params/table2.json --out
            ${WORK}/table2.props)
if(FC)
  extract(${SRC_DIR}/docs/umat.md fortran ${WORK}/triaxial.f90)
  run_checked("" ${FC} ${WORK}/triaxial.f90 -L${libdir} -lcasmf_umat -Wl,-rpath,${libdir}
              -o ${WORK}/triaxial)
  execute_process(COMMAND ${WORK}/triaxial WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out)
  message(STATUS "docs/umat.md example: ${out}")
  if(rc OR NOT out MATCHES "q =   2\\.499409E\\+06 Pa")
    message(FATAL_ERROR "the docs/umat.md example did not print q =   2.499409E+06 Pa")
  endif()
endif()
