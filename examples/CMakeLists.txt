# SPDX-License-Identifier: MIT
# Each examples/<name>.cpp becomes the executable ${CMAKE_BINARY_DIR}/examples/<name>; no CMake edit needed.
# examples/ is on the include path, so drivers write #include "common/cli.hpp".
# With HDF5 the drivers link spmhd::hdf5 (snapshots, checkpoints, --restart); with toml++ they take --config FILE,
# whose reader (common/config_file.cpp) is compiled once into spmhd_driver_config.
if(SPMHD_HAVE_TOML)
    add_library(spmhd_driver_config STATIC "${CMAKE_CURRENT_SOURCE_DIR}/common/config_file.cpp")
    target_link_libraries(spmhd_driver_config PUBLIC spmhd::spmhd tomlplusplus::tomlplusplus PRIVATE spmhd_warnings)
    target_include_directories(spmhd_driver_config PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
    target_compile_definitions(spmhd_driver_config PUBLIC SPMHD_HAVE_TOML=1)
    if(SPMHD_HAVE_HDF5)
        target_link_libraries(spmhd_driver_config PUBLIC spmhd::hdf5)
    endif()
endif()

file(GLOB example_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
foreach(source IN LISTS example_sources)
    get_filename_component(name "${source}" NAME_WE)
    add_executable(${name} "${source}")
    target_link_libraries(${name} PRIVATE spmhd::spmhd spmhd_warnings)
    target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
    target_compile_definitions(${name} PRIVATE "SPMHD_GIT_REVISION=\"${SPMHD_GIT_REVISION}\"")
    if(SPMHD_HAVE_HDF5)
        target_link_libraries(${name} PRIVATE spmhd::hdf5)
    endif()
    if(SPMHD_HAVE_TOML)
        target_link_libraries(${name} PRIVATE spmhd_driver_config)
    endif()
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/examples")
endforeach()

# The timing driver is built as the benchmarks are (for this machine's vector width), so that its ns/particle/step
# can be set beside other codes' and beside bench_step; the physics drivers keep the portable flags.
option(SPMHD_TIMING_NATIVE "Compile examples/mhd_turbulence_box for this machine (SPMHD_NATIVE_FLAGS, as the benchmarks)" ON)
include(SpmhdNativeFlags)
if(SPMHD_TIMING_NATIVE AND TARGET mhd_turbulence_box)
    target_compile_options(mhd_turbulence_box PRIVATE "$<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:${SPMHD_NATIVE_FLAGS}>")
endif()
