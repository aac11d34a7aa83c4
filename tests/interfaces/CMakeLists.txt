# The C interface and the UMAT (docs/c-api.md, docs/umat.md). The test programs are C (and one
# Fortran host, built when a Fortran compiler is found). The UMAT hosts replay paths run by
# `casmf path` (fixtures below) and must reproduce them to 1e-10.
enable_language(C)
set(out ${CMAKE_BINARY_DIR}/tests/interfaces)
file(MAKE_DIRECTORY ${out})
set(data ${CMAKE_CURRENT_SOURCE_DIR}/data)

add_executable(test_c_api test_c_api.c)
find_package(Threads REQUIRED)
target_link_libraries(test_c_api PRIVATE casmf_c m Threads::Threads)
set_target_properties(test_c_api PROPERTIES C_STANDARD 11 RUNTIME_OUTPUT_DIRECTORY ${out})
add_test(NAME interfaces.c_api COMMAND test_c_api ${CMAKE_SOURCE_DIR}/data ${out})

add_executable(umat_host umat_host.c)
add_executable(test_umat test_umat.c)
foreach(t umat_host test_umat)
  target_link_libraries(${t} PRIVATE casmf_umat m Threads::Threads)
  set_target_properties(${t} PROPERTIES C_STANDARD 11 RUNTIME_OUTPUT_DIRECTORY ${out})
endforeach()

# PROPS: Table 2 with TEMP in kelvin, Table 1 with TEMP in degC, Table 2 with a thermal
# expansion (alpha_T 3e-5 1/K) in kelvin.
add_test(NAME interfaces.props_table2
         COMMAND casmf_umat_props ${CMAKE_SOURCE_DIR}/data/params/table2.json --out ${out}/table2_K.props)
add_test(NAME interfaces.props_table1
         COMMAND casmf_umat_props ${CMAKE_SOURCE_DIR}/data/params/table1.json --celsius
                 --out ${out}/table1_C.props)
add_test(NAME interfaces.props_table2_alpha
         COMMAND casmf_umat_props ${data}/table2_alpha.json --out ${out}/table2_alpha_K.props)
set_tests_properties(interfaces.props_table2 interfaces.props_table1
                     interfaces.props_table2_alpha PROPERTIES FIXTURES_SETUP umat_props)
add_test(NAME interfaces.umat COMMAND test_umat ${out}/table2_K.props)
set_tests_properties(interfaces.umat PROPERTIES FIXTURES_REQUIRED umat_props)

include(CheckLanguage)
check_language(Fortran)
if(CMAKE_Fortran_COMPILER)
  enable_language(Fortran)
  add_executable(umat_host_f umat_host.f90)
  target_link_libraries(umat_host_f PRIVATE casmf_umat)
  set_target_properties(umat_host_f PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${out}
                        Fortran_MODULE_DIRECTORY ${out}/modules)
else()
  message(STATUS "casmf: no Fortran compiler, the Fortran UMAT host is not built (gfortran)")
endif()

# path -> PROPS file of its material
set(props_umat_triaxial table2_K.props)
set(props_umat_plane_strain table2_alpha_K.props)
set(props_umat_thaw table1_C.props)
foreach(p umat_triaxial umat_thaw umat_plane_strain)
  add_test(NAME interfaces.path_${p}
           COMMAND casmf_cli path ${data}/${p}.json --out ${out}/${p} --no-plots)
  set_tests_properties(interfaces.path_${p} PROPERTIES FIXTURES_SETUP path_${p})
  set(args ${out}/${props_${p}} ${data}/${p}.plan ${out}/${p}/path.csv ${out}/${p}/summary.json)
  add_test(NAME interfaces.umat_host_c.${p} COMMAND umat_host ${args})
  set_tests_properties(interfaces.umat_host_c.${p} PROPERTIES
                       FIXTURES_REQUIRED "umat_props;path_${p}")
  if(TARGET umat_host_f)
    add_test(NAME interfaces.umat_host_fortran.${p} COMMAND umat_host_f ${args})
    set_tests_properties(interfaces.umat_host_fortran.${p} PROPERTIES
                         FIXTURES_REQUIRED "umat_props;path_${p}")
  endif()
endforeach()

# The examples of docs/c-api.md and docs/umat.md, built against the installed files.
set(fc "")
if(CMAKE_Fortran_COMPILER)
  set(fc ${CMAKE_Fortran_COMPILER})
endif()
add_test(NAME interfaces.doc_examples
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DWORK=${out}/doc_examples
                 -DSRC_DIR=${CMAKE_SOURCE_DIR} -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
                 -DCC=${CMAKE_C_COMPILER} -DFC=${fc}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_doc_examples.cmake)
