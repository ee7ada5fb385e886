# SPDX-License-Identifier: MIT
# Each benchmarks/bench_<area>.cpp becomes ${CMAKE_BINARY_DIR}/benchmarks/bench_<area>. Files provide their own
# BENCHMARK_MAIN(), so only benchmark::benchmark is linked (not benchmark::benchmark_main).
option(SPMHD_BENCH_NATIVE "Compile benchmarks for this machine (SPMHD_NATIVE_FLAGS: -O3 -march=native -fno-math-errno -mprefer-vector-width=512; benchmark targets only)" ON)
include(SpmhdNativeFlags)

file(GLOB bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
foreach(source IN LISTS bench_sources)
    get_filename_component(name "${source}" NAME_WE)
    add_executable(${name} "${source}")
    target_link_libraries(${name} PRIVATE spmhd::spmhd spmhd_warnings benchmark::benchmark)
    target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/benchmarks")
    if(SPMHD_BENCH_NATIVE)
        # PRIVATE to each benchmark: machine-specific flags never reach spmhd::spmhd or the tests.
        target_compile_options(${name} PRIVATE "$<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:${SPMHD_NATIVE_FLAGS}>")
    endif()
endforeach()
