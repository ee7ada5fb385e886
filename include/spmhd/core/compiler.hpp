// SPDX-License-Identifier: MIT
// Compiler hints shared by the pair loops.
#pragma once

#define SPMHD_DETAIL_PRAGMA(text) _Pragma(#text)

/// SPMHD_IVDEP, before a loop: its iterations are independent (no loop-carried dependence through memory), so the
/// compiler may vectorise it without run-time alias checks.  Used on the force loop, which reads particle fields and
/// writes only per-thread scratch.  (OpenMP `simd` is not used there: GCC turns the policy terms' by-reference Pair
/// and Rates into per-lane memory arrays before inlining, which blocks vectorisation.)
/// SPMHD_SIMD(clauses), before a loop: `#pragma omp simd clauses`.
/// Clang vectorises std::sqrt only without errno (-fno-math-errno, as the benchmarks build), and otherwise warns for
/// every loop that asks to be vectorised (-Wpass-failed); there the hints are left out and the loops stay scalar.
#if defined(__clang__) && !defined(__NO_MATH_ERRNO__)
#define SPMHD_IVDEP
#define SPMHD_SIMD(clauses)
#elif defined(__clang__)
#define SPMHD_IVDEP _Pragma("clang loop vectorize(assume_safety)")
#define SPMHD_SIMD(clauses) SPMHD_DETAIL_PRAGMA(omp simd clauses)
#elif defined(__GNUC__)
#define SPMHD_IVDEP _Pragma("GCC ivdep")
#define SPMHD_SIMD(clauses) SPMHD_DETAIL_PRAGMA(omp simd clauses)
#else
#define SPMHD_IVDEP
#define SPMHD_SIMD(clauses) SPMHD_DETAIL_PRAGMA(omp simd clauses)
#endif
