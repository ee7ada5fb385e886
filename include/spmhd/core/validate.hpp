// SPDX-License-Identifier: MIT
// Set-up validation: parameters, box and every particle field checked before a System computes anything.
#pragma once

#include "spmhd/core/box.hpp"
#include "spmhd/core/errors.hpp"
#include "spmhd/core/particles.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <string>
#include <vector>

namespace spmhd::validate {

namespace detail {
template <class... Ts>
[[noreturn]] void fail(const Ts&... parts) {
    throw InputError(spmhd::detail::cat("spmhd::System: ", parts...));
}
}  // namespace detail

/// Every per-particle field the System reads has one row per particle (a hand-built ParticleData may not: use
/// ParticleData::resize); the Euler potentials only where they give B (a solver without them releases them, so
/// another System may be built from its particles).
template <bool EulerPotentials = true, int Dim, int VDim, class Real>
void field_sizes(const ParticleData<Dim, VDim, Real>& ps) {
    const index_t n = ps.size();
    auto rows = [&](const char* name, index_t r) {
        if (r != n) detail::fail("field ", name, " has ", r, " rows for ", n, " particles (use ParticleData::resize)");
    };
    rows("x", ps.x.rows()); rows("v", ps.v.rows()); rows("h", ps.h.rows()); rows("u", ps.u.rows());
    rows("alpha", ps.alpha.rows()); rows("rho", ps.rho.rows()); rows("omega", ps.omega.rows());
    rows("B", ps.B.rows()); rows("Bevol", ps.Bevol.rows()); rows("alphaB", ps.alphaB.rows()); rows("psi", ps.psi.rows());
    if constexpr (EulerPotentials) {
        rows("euler_alpha", ps.euler_alpha.rows());
        rows("euler_beta", ps.euler_beta.rows());
    }
    rows("fixed", static_cast<index_t>(ps.fixed.size()));
}

/// One particle's fields (a = its index):
///   m, h > 0 and finite; u finite, and u >= 0 where the EOS evolves energy; x, v, B, psi, alpha, alphaB finite;
///   alpha, alphaB >= 0; rho finite and >= 0 (0: not given, the density pass computes it), > 0 for a fixed
///   (boundary) particle; Euler potentials finite where they give B.
template <bool EvolvesEnergy, bool EulerPotentials, int Dim, int VDim, class Real>
void particle_fields(const ParticleData<Dim, VDim, Real>& ps, index_t a) {
    auto bad = [a](const char* what, Real value, const char* rule) {
        detail::fail("particle ", a, " has ", what, " = ", value, " (", rule, ")");
    };
    // isfinite before any comparison: a NaN never reaches an ordered compare (which raises FE_INVALID)
    auto finite_positive = [&](const char* what, Real v) { if (!std::isfinite(v) || !(v > 0)) bad(what, v, "must be finite and > 0"); };
    finite_positive("mass m", ps.m[a]);
    finite_positive("smoothing length h", ps.h[a]);
    if (!std::isfinite(ps.u[a]) || (EvolvesEnergy && ps.u[a] < 0))
        bad("internal energy u", ps.u[a], EvolvesEnergy ? "must be finite and >= 0" : "must be finite");
    if (!std::isfinite(ps.rho[a]) || ps.rho[a] < 0) bad("density rho", ps.rho[a], "must be finite and >= 0");
    if (ps.is_fixed(a) && !(ps.rho[a] > 0)) bad("(fixed particle) density rho", ps.rho[a], "a boundary particle needs rho > 0");
    if (!std::isfinite(ps.alpha[a]) || ps.alpha[a] < 0) bad("viscosity parameter alpha", ps.alpha[a], "must be finite and >= 0");
    if (!std::isfinite(ps.alphaB[a]) || ps.alphaB[a] < 0) bad("resistivity parameter alphaB", ps.alphaB[a], "must be finite and >= 0");
    if (!std::isfinite(ps.psi[a])) bad("cleaning field psi", ps.psi[a], "must be finite");
    for (int k = 0; k < Dim; ++k)
        if (!std::isfinite(ps.x(a, k))) bad("a non-finite position component x", ps.x(a, k), "must be finite");
    for (int k = 0; k < VDim; ++k) {
        if (!std::isfinite(ps.v(a, k))) bad("a non-finite velocity component v", ps.v(a, k), "must be finite");
        if (!std::isfinite(ps.B(a, k))) bad("a non-finite magnetic field component B", ps.B(a, k), "must be finite");
    }
    if constexpr (EulerPotentials)
        if (!std::isfinite(ps.euler_alpha[a]) || !std::isfinite(ps.euler_beta[a]))
            bad("a non-finite Euler potential alpha_E", ps.euler_alpha[a], "alpha_E and beta_E must be finite");
}

/// Positions against the box: in a periodic direction x is wrapped into [lo, hi) (returns how many particles
/// were moved); in an open direction a particle outside [lo, hi] is an error.  Also: a kernel radius R h_a wider
/// than half a periodic box length cannot be represented with the minimum image (the h iteration would fail),
/// so it is refused here as bad input.
template <int Dim, int VDim, class Real>
index_t positions(const Box<Dim, Real>& box, ParticleData<Dim, VDim, Real>& ps, Real support) {
    index_t wrapped = 0;
    for (index_t a = 0; a < ps.size(); ++a) {
        bool moved = false;
        for (int k = 0; k < Dim; ++k) {
            const Real xk = ps.x(a, k);
            if (box.periodic[k]) {
                const Real w = box.wrap(k, xk);
                if (w != xk) { ps.x(a, k) = w; moved = true; }
                if (support * ps.h[a] > Real(0.5) * box.length(k))
                    detail::fail("particle ", a, " has a kernel radius R h = ", support * ps.h[a], " (h = ", ps.h[a],
                                 ") wider than half the periodic box length ", box.length(k), " in direction ", k,
                                 ": use more particles across the box, a wider box or a smaller h");
            } else if (!(xk >= box.lo[k] && xk <= box.hi[k])) {
                detail::fail("particle ", a, " is outside the open box in direction ", k, ": x = ", xk, " not in [",
                             box.lo[k], ", ", box.hi[k], "]");
            }
        }
        wrapped += moved ? 1 : 0;
    }
    return wrapped;
}

/// No two particles at the same position (r_ab = 0 has no kernel gradient direction, and the pair would act as
/// one heavy particle): sort the indices lexicographically by position, O(N log N), and compare neighbours in
/// that order.  Exact equality, after wrapping.
template <int Dim, int VDim, class Real>
void distinct_positions(const ParticleData<Dim, VDim, Real>& ps) {
    std::vector<index_t> order(static_cast<std::size_t>(ps.size()));
    std::iota(order.begin(), order.end(), index_t(0));
    auto less = [&](index_t a, index_t b) {
        for (int k = 0; k < Dim; ++k)
            if (ps.x(a, k) != ps.x(b, k)) return ps.x(a, k) < ps.x(b, k);
        return a < b;
    };
    std::sort(order.begin(), order.end(), less);
    for (std::size_t i = 1; i < order.size(); ++i) {
        const index_t a = order[i - 1], b = order[i];
        if ((ps.x.row(a) == ps.x.row(b)).all())
            detail::fail("particles ", std::min(a, b), " and ", std::max(a, b), " have the same position (",
                         ps.x.row(a), ")");
    }
}

/// Everything a System checks before its first density pass: the physics parameters (Phys::validate, which
/// names the parameter: negative alpha, hfact outside [hfact_K/2, 2 hfact_K], Courant number outside (0, 1), ...),
/// the box, the field sizes, every particle, the positions against the box and their distinctness.
/// Throws InputError (or the std::invalid_argument of a policy's own validate()) naming the parameter or the
/// particle and the value; returns the number of particles wrapped into the periodic box.
template <class Phys, int Dim, int VDim, class Real>
index_t system_input(const Phys& phys, const Box<Dim, Real>& box, ParticleData<Dim, VDim, Real>& ps) {
    phys.validate();
    box.validate();
    if (ps.size() == 0) detail::fail("no particles");
    field_sizes<Phys::euler_potentials>(ps);
    for (index_t a = 0; a < ps.size(); ++a)
        particle_fields<Phys::eos_type::evolves_energy, Phys::euler_potentials>(ps, a);
    const index_t wrapped = positions(box, ps, Real(Phys::kernel_type::support));
    distinct_positions(ps);
    return wrapped;
}

}  // namespace spmhd::validate
