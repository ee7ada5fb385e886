# SPDX-License-Identifier: MIT
# Optional components, on when their dependency is found:
#   spmhd::hdf5   HDF5 snapshots, checkpoints and restarts (include/spmhd/io/{snapshot,checkpoint}.hpp);
#                 links the HDF5 C library and defines SPMHD_HAS_HDF5=1.  Debian: libhdf5-dev.
#   toml++        --config FILE for the example drivers (examples/common/config_file.cpp).  Debian: libtomlplusplus-dev.
# SPMHD_WITH_HDF5 / SPMHD_WITH_TOML = AUTO (default: use if found), ON (required) or OFF.
include_guard(GLOBAL)

set(SPMHD_WITH_HDF5 AUTO CACHE STRING "HDF5 snapshots and checkpoints: AUTO, ON or OFF")
set(SPMHD_WITH_TOML AUTO CACHE STRING "TOML parameter files for the example drivers: AUTO, ON or OFF")
set_property(CACHE SPMHD_WITH_HDF5 PROPERTY STRINGS AUTO ON OFF)
set_property(CACHE SPMHD_WITH_TOML PROPERTY STRINGS AUTO ON OFF)

# HDF5 (the C library only: the C++ bindings are not used)
set(SPMHD_HAVE_HDF5 OFF)
if(NOT SPMHD_WITH_HDF5 STREQUAL "OFF")
    # FindHDF5 test-compiles a C program: enable C where a C compiler exists (the library itself stays C++)
    include(CheckLanguage)
    check_language(C)
    if(CMAKE_C_COMPILER)
        enable_language(C)
        find_package(HDF5 QUIET COMPONENTS C)
    endif()
    if(HDF5_FOUND)
        set(SPMHD_HAVE_HDF5 ON)
        add_library(spmhd_hdf5 INTERFACE)
        add_library(spmhd::hdf5 ALIAS spmhd_hdf5)
        target_link_libraries(spmhd_hdf5 INTERFACE spmhd hdf5::hdf5)
        target_compile_definitions(spmhd_hdf5 INTERFACE SPMHD_HAS_HDF5=1)
        message(STATUS "spmhd: found HDF5 ${HDF5_VERSION}: snapshots, checkpoints and restarts are on")
    elseif(SPMHD_WITH_HDF5 STREQUAL "ON")
        message(FATAL_ERROR "spmhd: SPMHD_WITH_HDF5=ON but HDF5 (C) was not found. On Debian/Ubuntu: "
                            "apt-get install libhdf5-dev (or run scripts/install-deps.sh)")
    else()
        message(STATUS "spmhd: HDF5 not found: snapshots, checkpoints and --restart are OFF (CSV output only). "
                       "To turn them on: apt-get install libhdf5-dev (or scripts/install-deps.sh), then reconfigure")
    endif()
endif()

if(SPMHD_WITH_HDF5 STREQUAL "OFF")
    message(STATUS "spmhd: SPMHD_WITH_HDF5=OFF: snapshots, checkpoints and --restart are off (CSV output only)")
endif()

# toml++ (Debian ships it as a compiled library with its headers)
set(SPMHD_HAVE_TOML OFF)
if(NOT SPMHD_WITH_TOML STREQUAL "OFF")
    find_package(tomlplusplus 3 QUIET)
    if(tomlplusplus_FOUND)
        set(SPMHD_HAVE_TOML ON)
        message(STATUS "spmhd: found toml++ ${tomlplusplus_VERSION}: the drivers take --config FILE")
    elseif(SPMHD_WITH_TOML STREQUAL "ON")
        message(FATAL_ERROR "spmhd: SPMHD_WITH_TOML=ON but toml++ was not found. On Debian/Ubuntu: "
                            "apt-get install libtomlplusplus-dev (or run scripts/install-deps.sh)")
    else()
        message(STATUS "spmhd: toml++ not found: the drivers' --config is OFF. To turn it on: "
                       "apt-get install libtomlplusplus-dev (or scripts/install-deps.sh), then reconfigure")
    endif()
endif()

if(SPMHD_WITH_TOML STREQUAL "OFF")
    message(STATUS "spmhd: SPMHD_WITH_TOML=OFF: the drivers' --config is off")
endif()

# The git revision recorded in snapshots (/Code); "unknown" outside a checkout.
set(SPMHD_GIT_REVISION "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
    execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${PROJECT_SOURCE_DIR}" describe --always --dirty --abbrev=12
                    OUTPUT_VARIABLE _rev OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _rc)
    if(_rc EQUAL 0 AND _rev)
        set(SPMHD_GIT_REVISION "${_rev}")
    endif()
endif()
