# SPDX-License-Identifier: MIT
# spmhd: header-only C++20 SPMHD library. Works both from find_package(spmhd) and from add_subdirectory().
cmake_minimum_required(VERSION 3.21)  # PROJECT_IS_TOP_LEVEL

# The version has a single source: the macros in include/spmhd/version.hpp.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/include/spmhd/version.hpp" _spmhd_version_lines
     REGEX "^#define SPMHD_VERSION_(MAJOR|MINOR|PATCH) +[0-9]+")
foreach(_part MAJOR MINOR PATCH)
    string(REGEX MATCH "SPMHD_VERSION_${_part} +([0-9]+)" _match "${_spmhd_version_lines}")
    if(NOT _match)
        message(FATAL_ERROR "spmhd: SPMHD_VERSION_${_part} not found in include/spmhd/version.hpp")
    endif()
    set(_spmhd_version_${_part} "${CMAKE_MATCH_1}")
endforeach()

project(spmhd
        VERSION ${_spmhd_version_MAJOR}.${_spmhd_version_MINOR}.${_spmhd_version_PATCH}
        DESCRIPTION "Header-only smoothed particle magnetohydrodynamics"
        LANGUAGES CXX)

option(SPMHD_BUILD_TESTS "Build the Catch2 tests" ${PROJECT_IS_TOP_LEVEL})
option(SPMHD_BUILD_EXAMPLES "Build the example drivers" ${PROJECT_IS_TOP_LEVEL})
option(SPMHD_BUILD_BENCHMARKS "Build the Google benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(SPMHD_INSTALL "Generate the install target" ${PROJECT_IS_TOP_LEVEL})
option(SPMHD_WERROR "Turn warnings into errors in spmhd's own tests, examples and benchmarks" OFF)
option(SPMHD_EIGEN_SIMD "Let Eigen vectorise its own small fixed-size operations (blocks the compiler from vectorising the pair loops across pairs)" OFF)

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (Debug, Release, RelWithDebInfo, MinSizeRel)" FORCE)
    set_property(CACHE CMAKE_BUILD_TYPE PROPERTY STRINGS Debug Release RelWithDebInfo MinSizeRel)
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(SpmhdDependencies)  # spmhd_require_package()

# --- dependencies of the library itself ----------------------------------------------------------------------
spmhd_require_package(Eigen3 3.4 DEBIAN libeigen3-dev ARGS NO_MODULE)

find_package(OpenMP COMPONENTS CXX)
if(NOT OpenMP_CXX_FOUND)
    message(FATAL_ERROR
            "spmhd needs OpenMP (its headers use #pragma omp) and none was found for ${CMAKE_CXX_COMPILER_ID} "
            "${CMAKE_CXX_COMPILER_VERSION}. g++ ships it; for clang++ on Debian: apt-get install libomp-dev "
            "(or run scripts/install-deps.sh).")
endif()

# --- the library --------------------------------------------------------------------------------------------
add_library(spmhd INTERFACE)
add_library(spmhd::spmhd ALIAS spmhd)
target_compile_features(spmhd INTERFACE cxx_std_20)
target_include_directories(spmhd INTERFACE
                           $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(spmhd INTERFACE Eigen3::Eigen OpenMP::OpenMP_CXX)
# The pair loops are vectorised by the compiler across neighbour pairs.  Eigen's own SIMD on the 2- and 3-vectors
# inside them (partial packets of one vector) defeats that: GCC and Clang then keep the loop scalar.  So every
# target using spmhd builds Eigen without its explicit vectorisation (the same in all of them, as Eigen requires).
if(NOT SPMHD_EIGEN_SIMD)
    target_compile_definitions(spmhd INTERFACE EIGEN_DONT_VECTORIZE)
endif()

# Warnings for spmhd's own tests, examples and benchmarks only: never exported, never installed.
include(SpmhdWarnings)  # spmhd_warnings

# Optional components: spmhd::hdf5 (snapshots, checkpoints) and toml++ (the drivers' --config).
include(SpmhdOptionalDeps)

# --- extras (top-level builds only, by default) -------------------------------------------------------------
if(SPMHD_BUILD_TESTS)
    spmhd_require_package(Catch2 2.13 DEBIAN catch2)
    enable_testing()
    add_subdirectory(tests)
endif()
if(SPMHD_BUILD_EXAMPLES)
    add_subdirectory(examples)
endif()
if(SPMHD_BUILD_BENCHMARKS)
    spmhd_require_package(benchmark "" DEBIAN libbenchmark-dev)
    add_subdirectory(benchmarks)
endif()

# --- install and package ------------------------------------------------------------------------------------
if(SPMHD_INSTALL)
    include(CMakePackageConfigHelpers)
    set(SPMHD_CMAKE_DIR "${CMAKE_INSTALL_DATADIR}/cmake/spmhd")

    install(TARGETS spmhd EXPORT spmhdTargets)
    install(DIRECTORY include/ DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
    install(EXPORT spmhdTargets NAMESPACE spmhd:: DESTINATION "${SPMHD_CMAKE_DIR}")

    configure_package_config_file(cmake/spmhdConfig.cmake.in "${PROJECT_BINARY_DIR}/spmhdConfig.cmake"
                                  INSTALL_DESTINATION "${SPMHD_CMAKE_DIR}")
    # Header-only: the same package serves 32- and 64-bit consumers.
    write_basic_package_version_file("${PROJECT_BINARY_DIR}/spmhdConfigVersion.cmake"
                                     COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
    install(FILES "${PROJECT_BINARY_DIR}/spmhdConfig.cmake" "${PROJECT_BINARY_DIR}/spmhdConfigVersion.cmake"
            DESTINATION "${SPMHD_CMAKE_DIR}")
endif()
