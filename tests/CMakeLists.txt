# SPDX-License-Identifier: MIT
# spmhd's tests. Files are picked up by glob: adding a test never needs a CMake edit.
#   tests/unit/<area>/test_<stem>.cpp  -> executable and ctest test test_<area>_<stem>, LABELS unit;<area>
#   tests/unit/<area>/test_*_slow.cpp  -> as above, plus LABEL slow (skip with ctest -LE slow)
#   tests/static/test_<stem>.cpp       -> test_static_<stem>, LABELS static
#   tests/compile_fail/<name>.cpp      -> compile_fail_<name>_ok (must build) and ctest compile_fail.<name>
#   include/spmhd/**/*.hpp (no detail/) -> one generated TU each in spmhd_headers_check
#   tests/package/                     -> package.find_package and package.add_subdirectory
include(SpmhdTesting)
set(SPMHD_TESTS_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

# Catch2's main, compiled once; any other tests/support/*.cpp (shared, non-inline helpers) joins it.
file(GLOB support_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp")
add_library(spmhd_catch_main OBJECT ${support_sources})
target_link_libraries(spmhd_catch_main PUBLIC Catch2::Catch2 PRIVATE spmhd::spmhd spmhd_warnings)
target_include_directories(spmhd_catch_main PRIVATE "${SPMHD_TESTS_DIR}")

# Unit tests: tests/unit/<area>[/<sub>...]/test_<stem>.cpp.
file(GLOB_RECURSE unit_sources CONFIGURE_DEPENDS RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}/unit"
     "${CMAKE_CURRENT_SOURCE_DIR}/unit/*test_*.cpp")
foreach(rel IN LISTS unit_sources)
    get_filename_component(file "${rel}" NAME_WE)
    if(NOT file MATCHES "^test_")
        continue()
    endif()
    get_filename_component(dir "${rel}" DIRECTORY)
    string(REPLACE "/" "_" dir_id "${dir}")
    string(REGEX REPLACE "^test_" "" stem "${file}")
    if(dir_id)
        set(target test_${dir_id}_${stem})
        string(REGEX REPLACE "/.*" "" area "${dir}")
        set(labels unit ${area})
    else()
        set(target test_${stem})
        set(labels unit)
    endif()
    if(stem MATCHES "_slow$")
        list(APPEND labels slow)
    endif()
    # tests/unit/io/ needs the HDF5 component (spmhd::hdf5)
    if(area STREQUAL "io" AND NOT SPMHD_HAVE_HDF5)
        message(STATUS "spmhd: ${target} not built (no HDF5 component: apt-get install libhdf5-dev)")
        continue()
    endif()
    spmhd_add_catch_test(${target} "${CMAKE_CURRENT_SOURCE_DIR}/unit/${rel}" LABELS ${labels})
    if(area STREQUAL "io")
        target_link_libraries(${target} PRIVATE spmhd::hdf5)
    endif()
endforeach()

# The vector paths of the compaction, the gather-transpose, the column sums and extra_pairs' tag test
# (core/compress.hpp, core/transpose.hpp, core/column_sums.hpp, neighbours/neighbour_list.hpp; AVX-512) are compiled
# only for a machine that has them: these tests are built for the machine they run on, so that there they check the
# vector path against the scalar definition.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-march=native SPMHD_HAVE_MARCH_NATIVE)
foreach(native_test IN ITEMS test_core_compress test_core_transpose test_core_column_sums
                            test_neighbours_neighbour_list)
    if(SPMHD_HAVE_MARCH_NATIVE AND TARGET ${native_test})
        target_compile_options(${native_test} PRIVATE -march=native)
    endif()
endforeach()

# Static tests (concepts and traits checked with static_assert, plus any run-time cases).
file(GLOB static_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/static/test_*.cpp")
foreach(source IN LISTS static_sources)
    get_filename_component(file "${source}" NAME_WE)
    string(REGEX REPLACE "^test_" "" stem "${file}")
    spmhd_add_catch_test(test_static_${stem} "${source}" LABELS static)
endforeach()

# Compile-fail tests.
file(GLOB compile_fail_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/*.cpp")
foreach(source IN LISTS compile_fail_sources)
    spmhd_add_compile_fail_test("${source}")
endforeach()

# Every public header compiles on its own (the HDF5 ones with spmhd::hdf5, or not at all without HDF5).
spmhd_add_headers_check(spmhd_headers_check "${PROJECT_SOURCE_DIR}/include")
if(TARGET spmhd_headers_check AND SPMHD_HAVE_HDF5)
    target_link_libraries(spmhd_headers_check PRIVATE spmhd::hdf5)
endif()

# Packaging: find_package() after install, and add_subdirectory().
add_subdirectory(package)

# The example drivers' command-line and output contract (tests/drivers/).
if(SPMHD_BUILD_EXAMPLES)
    add_subdirectory(drivers)
endif()
