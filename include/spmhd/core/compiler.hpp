// SPDX-License-Identifier: MIT
// Compiler hints shared by the pair loops.
#pragma once

/// Before a loop: its iterations are independent (no loop-carried dependence through memory), so the compiler may
/// vectorise it without run-time alias checks.  Used on the pair loops, which read particle fields and write only
/// per-thread scratch.  (OpenMP `simd` is not used there: GCC turns the policy terms' by-reference Pair and Rates
/// into per-lane memory arrays before inlining, which blocks vectorisation.)
#if defined(__clang__)
#define SPMHD_IVDEP _Pragma("clang loop vectorize(assume_safety)")
#elif defined(__GNUC__)
#define SPMHD_IVDEP _Pragma("GCC ivdep")
#else
#define SPMHD_IVDEP
#endif
