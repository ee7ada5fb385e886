# SPDX-License-Identifier: MIT
# SPMHD_NATIVE_FLAGS: the compile options of the targets built for the machine they run on (the benchmarks and the
# timing driver examples/mhd_turbulence_box; never spmhd::spmhd or the tests): -O3 -march=native -fno-math-errno,
# and -mprefer-vector-width=512 where the compiler accepts it.  GCC 12 tunes some AVX-512 machines for 256-bit
# vectors (an Intel Xeon here, that -march=native takes for rocketlake), and there the pair loops ran faster at the
# full width: force_mhd/64 -9%, density/64 -6%, step/64 -5% (benchmarks/README.md).  Where there is no AVX-512 the
# option changes nothing.
include(CheckCXXCompilerFlag)
set(SPMHD_NATIVE_FLAGS -O3 -march=native -fno-math-errno)
check_cxx_compiler_flag(-mprefer-vector-width=512 SPMHD_HAVE_PREFER_VECTOR_WIDTH)
if(SPMHD_HAVE_PREFER_VECTOR_WIDTH)
    list(APPEND SPMHD_NATIVE_FLAGS -mprefer-vector-width=512)
endif()
