// SPDX-License-Identifier: MIT
// ParticleData: the structure-of-arrays store of every per-particle field.
#pragma once

#include "spmhd/core/types.hpp"

#include <algorithm>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

namespace spmhd {

/// Per-particle fields, stored as structure-of-arrays (SoA).
///
/// Every scalar field is one contiguous Eigen column; every vector field is an N x Dim (or N x VDim)
/// *column-major* Eigen array, so each component (all x, then all y, ...) is contiguous:
/// `x.col(0).innerStride() == 1`.  A Dim x N array would interleave the components per particle (AoS).
/// Why SoA: the pair loops stream the same few fields of many neighbours; SoA keeps each of them in
/// dense cache lines and lets the compiler vectorise loops over particles with unit-stride loads.
/// Inside the pair loops a particle's vector is gathered into a fixed-size `Vec<Dim>` in registers.
///
/// `Dim` is the spatial dimension (positions); `VDim >= Dim` the number of velocity components, so that
/// 1D and 2D problems may carry v_y, v_z ("1.5D / 2.5D", as the Brio-Wu and Alfven-wave tests need).
template <int Dim, int VDim = Dim, class Real = double>
struct ParticleData {
    static_assert(Dim >= 1 && Dim <= 3, "spmhd::ParticleData: the spatial dimension must be 1, 2 or 3");
    static_assert(VDim >= Dim && VDim <= 3, "spmhd::ParticleData: need Dim <= VDim <= 3 velocity components");

    using real_type = Real;
    using Scalars = Eigen::Array<Real, Eigen::Dynamic, 1>;
    template <int N>
    using Vectors = Eigen::Array<Real, Eigen::Dynamic, N, Eigen::ColMajor>;  // N x comps, col-major = SoA

    static constexpr int dim = Dim;
    static constexpr int vdim = VDim;

    // evolved or set-up fields
    Vectors<Dim> x;     ///< position
    Vectors<VDim> v;    ///< velocity
    Scalars m;          ///< mass
    Scalars h;          ///< smoothing length
    Scalars u;          ///< specific internal energy
    Scalars alpha;      ///< artificial-viscosity parameter (constant or evolved by a switch)
    std::vector<std::uint8_t> fixed;  ///< 1: boundary particle, held at its initial state
    Vectors<VDim> Bevol;  ///< evolved magnetic variable B/rho (MHD only; zero otherwise)
    Scalars alphaB;       ///< artificial-resistivity parameter (MHD only)
    Scalars psi;          ///< cleaning field: psi (constant-speed schemes) or psi/c_h (variable speed)
    Scalars euler_alpha;  ///< Euler potential alpha_E (divb::EulerPotentials)
    Scalars euler_beta;   ///< Euler potential beta_E (3D divb::EulerPotentials; beta_E = z in 2D)

    // derived fields (recomputed by System::compute_rates)
    Scalars rho;        ///< density, rho_a = sum_b m_b W(r_ab, h_a)
    Scalars omega;      ///< grad-h term Omega_a (Price 2012, eq. 29)
    Scalars P;          ///< pressure
    Scalars cs;         ///< sound speed
    Scalars divv;       ///< SPH estimate of div v
    Scalars shear2;     ///< tr(S S^T) of the traceless symmetric velocity-gradient tensor (Cullen & Dehnen 2010)
    Vectors<VDim> a;    ///< acceleration dv/dt
    Scalars du;         ///< du/dt
    Scalars vsig;       ///< largest signal speed over the neighbours (Courant condition)
    Scalars switch_sum; ///< pair-accumulated quantity a switch may need (e.g. Cullen & Dehnen's R_a)
    Scalars ddivv_dt;   ///< d(div v)/dt between the last two density passes (System: h predictor, Cullen & Dehnen)
    Scalars w_self;     ///< self-contribution m_a W(0, h_a) to the density sum
    Vectors<VDim> B;    ///< magnetic field B = rho (B/rho), units with magnetic pressure B^2/2 (mu_0 = 1)
    Vectors<VDim> dBevol;  ///< d(B/rho)/dt
    Scalars divB;       ///< SPH div B (difference operator, Price 2012 eq. 83)
    Scalars gradB;      ///< |grad B| (Frobenius norm of the SPH gradient; Tricco & Price 2013 switch)
    Scalars dpsi;       ///< rate of the evolved cleaning field
    Scalars ch;         ///< cleaning speed c_h
    Vectors<VDim> J;    ///< current density J = curl B (non-ideal MHD; difference curl, Price 2012 eq. 84; J, D
                        ///< and eta are empty in a System without non-ideal terms)
    Vectors<VDim> D;    ///< non-ideal electric-field term D = eta_O J + eta_H J x Bhat - eta_A (J x Bhat) x Bhat
    Scalars eta;        ///< sum of the non-ideal diffusion coefficients |eta| (timestep)

    index_t size() const noexcept { return static_cast<index_t>(m.size()); }

    /// Resize every field to n particles; new entries are zero (not fixed).
    void resize(index_t n) {
        const index_t old = size();
        auto grow = [n, old](auto& col) {  // a released field (0 rows) comes back as zeros
            const bool released = col.rows() == 0 && old > 0;
            col.conservativeResize(n, Eigen::NoChange);
            if (released) col.setZero();
        };
        grow(x); grow(v); grow(m); grow(h); grow(u); grow(alpha);
        grow(rho); grow(omega); grow(P); grow(cs); grow(divv); grow(shear2); grow(a); grow(du); grow(vsig);
        grow(switch_sum); grow(ddivv_dt); grow(w_self);
        grow(Bevol); grow(alphaB); grow(B); grow(dBevol); grow(divB); grow(gradB);
        grow(psi); grow(euler_alpha); grow(euler_beta); grow(dpsi); grow(ch); grow(J); grow(D); grow(eta);
        if (n > old) {
            const auto k = n - old;
            x.bottomRows(k).setZero(); v.bottomRows(k).setZero(); m.tail(k).setZero(); h.tail(k).setZero();
            u.tail(k).setZero(); alpha.tail(k).setZero(); rho.tail(k).setZero(); omega.tail(k).setOnes();
            P.tail(k).setZero(); cs.tail(k).setZero(); divv.tail(k).setZero(); shear2.tail(k).setZero();
            a.bottomRows(k).setZero(); du.tail(k).setZero(); vsig.tail(k).setZero();
            switch_sum.tail(k).setZero(); ddivv_dt.tail(k).setZero(); w_self.tail(k).setZero();
            Bevol.bottomRows(k).setZero(); alphaB.tail(k).setZero(); B.bottomRows(k).setZero();
            dBevol.bottomRows(k).setZero(); divB.tail(k).setZero(); gradB.tail(k).setZero();
            psi.tail(k).setZero(); euler_alpha.tail(k).setZero(); euler_beta.tail(k).setZero(); dpsi.tail(k).setZero();
            ch.tail(k).setZero(); J.bottomRows(k).setZero(); D.bottomRows(k).setZero(); eta.tail(k).setZero();
        }
        fixed.resize(static_cast<std::size_t>(n), 0);
    }

    /// Free the non-ideal MHD fields J, D and eta (0 rows), which a solver without non-ideal terms never reads
    /// (System does this for such solvers: 56 bytes per particle).  resize() gives them rows again.
    void release_nonideal_fields() {
        J.resize(0, Eigen::NoChange);
        D.resize(0, Eigen::NoChange);
        eta.resize(0);
    }
    /// Free the Euler potentials alpha_E and beta_E (0 rows), which a solver without divb::EulerPotentials never
    /// reads (System does this for such solvers: 16 bytes per particle).  resize() gives them rows again.
    void release_euler_potentials() {
        euler_alpha.resize(0);
        euler_beta.resize(0);
    }

    /// Reorder every field: particle j becomes the particle order[j] was (order: a permutation of 0 .. size()-1).
    /// One component at a time through one scratch column, so that it needs 8 bytes per particle beside the fields.
    void permute(const index_t* order) {
        Scalars column(size());
        permute(order, column.data());
    }
    /// The same through the caller's scratch column of size() numbers (System: its idle step scratch).
    void permute(const index_t* order, Real* scratch) {
        const index_t n = size();
        auto move_rows = [&](auto& col) {
            if (col.rows() == 0) return;  // a released field (release_nonideal_fields) stays empty
            for (Eigen::Index k = 0; k < col.cols(); ++k) {
                Real* c = col.col(k).data();
#pragma omp parallel for schedule(static)
                for (index_t j = 0; j < n; ++j) scratch[j] = c[order[j]];
                std::copy(scratch, scratch + n, c);
            }
        };
        move_rows(x); move_rows(v); move_rows(m); move_rows(h); move_rows(u); move_rows(alpha);
        move_rows(rho); move_rows(omega); move_rows(P); move_rows(cs); move_rows(divv); move_rows(shear2);
        move_rows(a); move_rows(du); move_rows(vsig); move_rows(switch_sum); move_rows(ddivv_dt); move_rows(w_self);
        move_rows(Bevol); move_rows(alphaB); move_rows(B); move_rows(dBevol); move_rows(divB); move_rows(gradB);
        move_rows(psi); move_rows(euler_alpha); move_rows(euler_beta); move_rows(dpsi); move_rows(ch); move_rows(J);
        move_rows(D); move_rows(eta);
        std::vector<std::uint8_t> f(fixed.size());
        for (index_t j = 0; j < n; ++j) f[static_cast<std::size_t>(j)] = fixed[static_cast<std::size_t>(order[j])];
        fixed = std::move(f);
    }

    /// Position of particle a as a fixed-size vector.
    Vec<Dim, Real> pos(index_t i) const { return x.row(i).transpose().matrix(); }
    /// Velocity of particle a as a fixed-size vector.
    Vec<VDim, Real> vel(index_t i) const { return v.row(i).transpose().matrix(); }
    /// Magnetic field of particle a as a fixed-size vector.
    Vec<VDim, Real> mag(index_t i) const { return B.row(i).transpose().matrix(); }
    bool is_fixed(index_t i) const noexcept { return fixed[static_cast<std::size_t>(i)] != 0; }
};

}  // namespace spmhd
