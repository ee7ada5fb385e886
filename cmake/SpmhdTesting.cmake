# SPDX-License-Identifier: MIT
# Helpers for tests/CMakeLists.txt: one executable per test file, compile-fail tests, the headers check.
include_guard(GLOBAL)

# spmhd_add_catch_test(<target> <source> LABELS <label>...)
# One executable, one ctest entry of the same name, run from the build directory of tests/.
function(spmhd_add_catch_test target source)
    cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "LABELS")
    add_executable(${target} "${source}")
    target_link_libraries(${target} PRIVATE spmhd_catch_main spmhd::spmhd spmhd_warnings Catch2::Catch2)
    target_include_directories(${target} PRIVATE "${SPMHD_TESTS_DIR}")
    target_compile_definitions(${target} PRIVATE "SPMHD_TESTS_DIR=\"${SPMHD_TESTS_DIR}\"")
    add_test(NAME ${target} COMMAND ${target} WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
    # ctest runs tests side by side: one OpenMP thread each, idle threads sleeping rather than spinning
    # (tests that compare thread counts set them explicitly)
    set_tests_properties(${target} PROPERTIES LABELS "${arg_LABELS}" ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=PASSIVE")
endfunction()

# spmhd_add_compile_fail_test(<source>)
# Eigen's failtest pattern. The file must compile as it is (object library <name>_ok, part of `all`), and must
# fail to compile with SPMHD_SHOULD_FAIL defined (EXCLUDE_FROM_ALL target compile_fail_<name>, which the ctest
# test compile_fail.<name> builds). A line "// SPMHD_EXPECT_ERROR: <regex>" in the file makes the test also
# require that regex in the compiler output, so that an unrelated error (a typo) does not count as a pass.
function(spmhd_add_compile_fail_test source)
    get_filename_component(name "${source}" NAME_WE)
    set(ok_target compile_fail_${name}_ok)
    set(fail_target compile_fail_${name})

    add_library(${ok_target} OBJECT "${source}")
    target_link_libraries(${ok_target} PRIVATE spmhd::spmhd spmhd_warnings)
    target_include_directories(${ok_target} PRIVATE "${SPMHD_TESTS_DIR}")

    add_library(${fail_target} OBJECT EXCLUDE_FROM_ALL "${source}")
    target_link_libraries(${fail_target} PRIVATE spmhd::spmhd spmhd_warnings)
    target_include_directories(${fail_target} PRIVATE "${SPMHD_TESTS_DIR}")
    target_compile_definitions(${fail_target} PRIVATE SPMHD_SHOULD_FAIL)

    add_test(NAME compile_fail.${name}
             COMMAND "${CMAKE_COMMAND}" --build "${CMAKE_BINARY_DIR}" --target ${fail_target} --config $<CONFIG>
             WORKING_DIRECTORY "${CMAKE_BINARY_DIR}")
    file(STRINGS "${source}" expect REGEX "^// *SPMHD_EXPECT_ERROR: *")
    if(expect)
        list(GET expect 0 expect)
        string(REGEX REPLACE "^// *SPMHD_EXPECT_ERROR: *" "" expect "${expect}")
        # With a pass regex ctest ignores the exit status: the build must print the expected error.
        set_tests_properties(compile_fail.${name} PROPERTIES PASS_REGULAR_EXPRESSION "${expect}")
    else()
        set_tests_properties(compile_fail.${name} PROPERTIES WILL_FAIL TRUE)
    endif()
    # Several of these share one build tree; keep them from running the build tool at the same time.
    set_tests_properties(compile_fail.${name} PROPERTIES LABELS compile_fail RESOURCE_LOCK spmhd_build_tree)
endfunction()

# spmhd_add_headers_check(<target> <include dir>)
# HighFive's pattern: one generated TU per public header (everything under <include dir>/spmhd except detail/),
# each including only that header, built into one object library, so a header that misses an #include fails.
function(spmhd_add_headers_check target include_dir)
    file(GLOB_RECURSE headers CONFIGURE_DEPENDS RELATIVE "${include_dir}" "${include_dir}/spmhd/*.hpp")
    list(FILTER headers EXCLUDE REGEX "(^|/)detail/")
    if(NOT SPMHD_HAVE_HDF5)  # these #error without the spmhd::hdf5 component
        list(FILTER headers EXCLUDE REGEX "^spmhd/io/(hdf5|snapshot|checkpoint|xdmf)\\.hpp$")
    endif()
    set(sources "")
    foreach(header IN LISTS headers)
        string(REGEX REPLACE "[/.]" "_" stem "${header}")
        set(tu "${CMAKE_CURRENT_BINARY_DIR}/headers/include_${stem}.cpp")
        # file(CONFIGURE) rewrites only when the content changes, so reconfiguring does not rebuild these.
        file(CONFIGURE OUTPUT "${tu}" CONTENT "#include <${header}>\n" @ONLY)
        list(APPEND sources "${tu}")
    endforeach()
    if(NOT sources)
        return()
    endif()
    add_library(${target} OBJECT ${sources})
    target_link_libraries(${target} PRIVATE spmhd::spmhd spmhd_warnings)
endfunction()
