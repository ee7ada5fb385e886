// SPDX-License-Identifier: MIT
// Floating-point exception traps for the test runs: invalid, divide-by-zero and overflow raise SIGFPE at the
// offending instruction (glibc feenableexcept), so a NaN or inf made by accident cannot hide behind a check that
// passes.  catch_main.cpp turns them on for every test unless SPMHD_FPE_TRAP=0; a test that feeds NaN or inf on
// purpose (to check that it is refused) holds a FpeTrapsOff for that part.
#pragma once

#include <cfenv>
#include <cstdlib>
#include <cstring>

namespace spmhd::test {

inline constexpr int trapped_fpe = FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW;

/// Trap unless the environment says SPMHD_FPE_TRAP=0.  Threads created later (OpenMP's) inherit the setting.
/// Returns whether traps are on.
inline bool enable_fpe_traps_from_env() {
    const char* env = std::getenv("SPMHD_FPE_TRAP");
    if (env && std::strcmp(env, "0") == 0) return false;
#if defined(__GLIBC__) && (defined(__x86_64__) || defined(__aarch64__))
    std::feclearexcept(FE_ALL_EXCEPT);
    return feenableexcept(trapped_fpe) != -1;
#else
    return false;
#endif
}

/// Scoped: no traps (for code that makes NaN or inf on purpose), the previous traps restored at the end.
class FpeTrapsOff {
public:
#if defined(__GLIBC__) && (defined(__x86_64__) || defined(__aarch64__))
    FpeTrapsOff() : saved_(fedisableexcept(trapped_fpe)) {}
    ~FpeTrapsOff() {
        std::feclearexcept(FE_ALL_EXCEPT);
        if (saved_ > 0) feenableexcept(saved_);
    }
#else
    FpeTrapsOff() = default;
#endif
    FpeTrapsOff(const FpeTrapsOff&) = delete;
    FpeTrapsOff& operator=(const FpeTrapsOff&) = delete;

private:
    [[maybe_unused]] int saved_ = 0;
};

}  // namespace spmhd::test
