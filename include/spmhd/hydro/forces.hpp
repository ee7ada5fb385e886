// SPDX-License-Identifier: MIT
// The force loop: pressure force and work with grad-h terms, plus every dissipation term, in gather form.
#pragma once

#include "spmhd/core/aligned_allocator.hpp"
#include "spmhd/core/box.hpp"
#include "spmhd/core/column_sums.hpp"
#include "spmhd/core/compiler.hpp"
#include "spmhd/core/particles.hpp"
#include "spmhd/core/step_scratch.hpp"
#include "spmhd/core/transpose.hpp"
#include "spmhd/dissipation/concepts.hpp"
#include "spmhd/divb/policies.hpp"
#include "spmhd/hydro/neighbour_record.hpp"
#include "spmhd/hydro/pair.hpp"
#include "spmhd/kernel/evaluate.hpp"
#include "spmhd/neighbours/neighbour_list.hpp"
#include "spmhd/nonideal/terms.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <tuple>
#include <type_traits>
#include <vector>

// Clang reports every vectorisation hint it cannot honour (-Wpass-failed), e.g. in unoptimised or -O1 builds, where
// it does not vectorise at all: the hints are requests, so that warning is off for these loops.
#if defined(__clang__)
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wpass-failed"
#endif

namespace spmhd::hydro {

/// Statistics of one force evaluation.
struct ForceStats {
    std::size_t pairs = 0;  ///< pairs visited (each interacting pair twice, once from each side)
};

namespace detail {
/// Fast magnetosonic speed along rhat: c_f^2 = 1/2 [ c^2 + v_A^2 + sqrt((c^2 + v_A^2)^2 - 4 c^2 (B.rhat)^2/rho) ]
/// (Price 2012, eq. 101), with v_A^2 = B^2/rho, from the separation r (r2 = |r|^2, rinv = 1/|r|) and Bd = B.r:
///   c_f = sqrt(s/2 + sqrt(s^2 |r|^2/4 - c^2 (B.r)^2/rho) / |r|),  s = c^2 + v_A^2,
/// so that the inner root waits for r^2 and B.r only, not for the division that gives 1/r^2.  (At r = 0, where
/// rinv = 0 and a pair contributes nothing, it gives sqrt(s/2).)
template <class Real>
Real fast_speed(Real cs2, Real vA2, Real Bd, Real r2, Real rinv, Real inv_rho) noexcept {
    const Real half_s = Real(0.5) * (cs2 + vA2);
    const Real inner2 = half_s * half_s * r2 - cs2 * (Bd * Bd * inv_rho);
    return std::sqrt(half_s + std::sqrt(std::max(Real(0), inner2)) * rinv);
}
}  // namespace detail

/// Fill dv/dt, du/dt and the signal speed of every free particle from the symmetric list (a neighbours::CsrList or
/// neighbours::SymmetricList)
/// (Price 2012, eqs. 35 and 37; Springel & Hernquist 2002):
///   dv_a/dt = -sum_b m_b [ P_a/(Omega_a rho_a^2) F_ab(h_a) + P_b/(Omega_b rho_b^2) F_ab(h_b) ] rhat_ab + terms,
///   du_a/dt =  P_a/(Omega_a rho_a^2) sum_b m_b (v_ab . rhat_ab) F_ab(h_a) + terms.
/// MHD (Price & Monaghan 2005; Price 2012, eqs. 86, 91, 95): the pressure is replaced by the Maxwell stress
///   S = -(P + B^2/2) I + B B,  dv_a/dt = sum_b m_b [ S_a.rhat F_ab(h_a)/(Omega_a rho_a^2) + S_b.rhat F_ab(h_b)/(Omega_b rho_b^2) ],
/// with the Borve et al. (2001) correction  -B_a sum_b m_b [ (B_a.rhat) F_ab(h_a)/(Omega_a rho_a^2) + (B_b.rhat) F_ab(h_b)/(Omega_b rho_b^2) ];
///   d(B_a/rho_a)/dt = -1/(Omega_a rho_a^2) sum_b m_b v_ab (B_a.rhat) F_ab(h_a)   (induction, grad-h form);
///   div B_a = -1/(Omega_a rho_a) sum_b m_b (B_a - B_b).rhat F_ab(h_a),  and likewise the full gradient for |grad B|.
/// div B control (Phys::divb_kind, compile time): the cleaning gradient and psi equation of divb/policies.hpp, the
/// Powell source terms, or nothing; with Euler potentials B is given (from the density pass) and not evolved.
/// `order` (optional) is the order in which to visit the particles, e.g. along the tree's Morton curve so that
/// consecutive particles share their neighbours' cache lines; it does not change any result.
/// Each particle accumulates only its own sums, in the fixed neighbour order of the list, so results are
/// bitwise identical for any number of threads; the pair force is exactly antisymmetric, so linear and
/// angular momentum are conserved to round-off.  The timestep signal speed is
///   v_sig,a = max_b [ max(c_a, c_b) + beta_dt max(0, -v_ab . rhat) ],  beta_dt = 2.
template <class Phys, int Dim, int VDim, class Real, class List>
ForceStats compute_forces(const Phys& phys, const Box<Dim, Real>& box, ParticleData<Dim, VDim, Real>& ps,
                          const List& list, const index_t* order = nullptr) {
    using K = typename Phys::kernel_type;
    constexpr Real R = Real(K::support);
    constexpr bool evolve_u = Phys::eos_type::evolves_energy;
    const index_t n = ps.size();
    std::size_t npairs = 0;
    Real L[Dim], half_L[Dim];  // the minimum image without a branch (minimum_image_select)
    box.image_periods(L, half_L);

    // scratch columns of the pair loop (see below): those summed first, the magnetic ones only with B (and the
    // cleaning gradient only with Dedner's), then the two factors of the field gradient's outer product
    // (simd::column_products), then v_sig's (a maximum; without B right after the first six: 7 columns, not 19)
    constexpr std::size_t c_dv = 0, c_du = 3, c_switch = 4, c_inside = 5, c_dB = 6, c_gp0 = 9, c_wB = 12, c_rhat = 15,
                          c_vsig = Phys::magnetic ? 18 : 6, columns = c_vsig + 1;
    constexpr std::size_t summed = !Phys::magnetic ? c_dB : Phys::divb_kind == divb::Kind::dedner ? c_wB : c_gp0;
    // every particle's neighbour record, in the calling thread's step scratch
    using Rec = detail::NeighbourRecord<Phys, Real>;
    const std::size_t record_end = static_cast<std::size_t>(n) * Rec::stride;
    Real* const records = spmhd::detail::step_scratch<Real>(record_end + simd::transpose_slack);
#pragma omp parallel for schedule(static)
    for (index_t b = 0; b < n; ++b) Rec::fill(ps, b, records + static_cast<std::size_t>(b) * Rec::stride);
    std::fill(records + record_end, records + record_end + simd::transpose_slack, Real(0));
#pragma omp parallel reduction(+ : npairs)
    {
    // Clang 14 vectorises the pair loop only where the terms' parameters are a copy that the loop's stores cannot
    // reach (otherwise it cannot prove the stores independent of their loads): its force phase took 3.96 times GCC
    // 12's without the copy.  GCC 12 vectorises the loop either way, and with the copy it took 1-2% longer.
#if defined(__clang__)
    const auto terms = phys.terms;
#else
    const auto& terms = phys.terms;
#endif
    line_aligned_vector<Real> scratch, nb_fields;  // pair columns; the neighbours' records as columns (whole lines)
    // guided: each thread takes long runs of consecutive slots (long stretches of the Morton curve, whose neighbour
    // records stay in its own core's caches) and ever shorter ones towards the end, for the balance; chunks of 64
    // handed out in turn split every stretch between the threads' caches (the 2-thread force phase took 3% longer
    // so on a quiet host, 13% on a loaded one; 1 thread: no difference)
#pragma omp for schedule(guided)
    for (index_t slot = 0; slot < n; ++slot) {
        const index_t a = order ? order[slot] : slot;
        if (ps.is_fixed(a)) {
            ps.a.row(a).setZero();
            ps.du[a] = 0;
            ps.vsig[a] = ps.cs[a];
            if constexpr (Phys::magnetic) { ps.dBevol.row(a).setZero(); ps.dpsi[a] = 0; }
            continue;
        }
        // a's own fields from its record where it has them (the same numbers as the columns, the switches rounded
        // as own_switch rounds them): a line or two that its neighbours' loops have usually just read, instead of a
        // dozen more columns streamed beside the records and the rates (force phase 0.97 at 64^3 and 32^3, 0.965 at
        // 1000:1, scripts/ab-step.sh; the same bits)
        const Real* own = records + static_cast<std::size_t>(a) * Rec::stride;
        Pair<Dim, VDim, Real> p;
        p.a = a;
        p.h_a = ps.h[a]; p.rho_a = own[Rec::rho]; p.Omega_a = own[Rec::omega];
        if constexpr (Rec::derived) p.P_a = 0, p.cs_a = 0;  // (set below)
        else p.P_a = own[Rec::P], p.cs_a = own[Rec::cs];
        p.u_a = own[Rec::u]; p.alpha_a = Rec::record_alpha(own);
        // c_s^2 of a for the fast speed; with Rec::derived P and c_s from (rho, u) as for every neighbour, so that
        // both sides of a pair see the same numbers whatever ps.P and ps.cs hold
        [[maybe_unused]] Real cs2_a = p.cs_a * p.cs_a;
        if constexpr (Rec::derived) {
            p.P_a = phys.eos.pressure(p.rho_a, p.u_a);
            cs2_a = phys.eos.sound_speed_squared(p.rho_a, p.u_a);
            p.cs_a = std::sqrt(cs2_a);
        }
        Vec<Dim, Real> xa;
        Vec<VDim, Real> va;
        for (int k = 0; k < Dim; ++k) xa[k] = own[Rec::x + static_cast<std::size_t>(k)];
        for (int k = 0; k < VDim; ++k) va[k] = own[Rec::v + static_cast<std::size_t>(k)];
        p.Omega_b = p.rho_b = 1;
        p.set_reciprocals();  // a's; b's per pair
        const Real hinv_a = Real(1) / p.h_a;
        const Real inv_OmRho2_a = p.inv_OmRho_a * p.inv_rho_a;  // 1/(Omega rho^2), as for b
        const Real Pa_term = p.P_a * inv_OmRho2_a;
        const Real Rha = R * p.h_a;
        Rates<VDim, Real> rates;
        rates.vsig = p.cs_a;
        p.cf_a = p.cs_a;
        p.cf_b = 0;
        [[maybe_unused]] Real Ba2 = 0, divB_sum = 0, psi_a = 0;
        [[maybe_unused]] Vec<Dim, Real> gradpsi_sum = Vec<Dim, Real>::Zero();
        constexpr divb::Kind clean = Phys::divb_kind;
        constexpr bool varspeed = clean == divb::Kind::constrained_varspeed;
        if constexpr (Phys::magnetic) psi_a = own[Rec::psi];  // (detail::cleaning_psi)
        [[maybe_unused]] Mat<VDim, Dim, Real> gradB_sum = Mat<VDim, Dim, Real>::Zero();
        [[maybe_unused]] Vec<3, Real> Da = Vec<3, Real>::Zero();
        if constexpr (Phys::nonideal_in_force_loop)
            for (int k = 0; k < VDim; ++k) Da[k] = own[Rec::D + static_cast<std::size_t>(k)];
        if constexpr (Phys::magnetic) {
            for (int k = 0; k < VDim; ++k) p.B_a[k] = own[Rec::B + static_cast<std::size_t>(k)];
            p.alphaB_a = Rec::record_alphaB(own);
            Ba2 = p.B_a.squaredNorm();
            rates.vsig = std::sqrt(cs2_a + Ba2 * p.inv_rho_a);
        } else {
            p.B_a.setZero();
            p.B_b.setZero();
            p.alphaB_a = p.alphaB_b = 0;
        }
        // The pair loop writes each pair's contributions to columns of a per-thread scratch array and the sums are
        // taken afterwards, column by column in the list's fixed order: the loop itself has no reductions, no
        // branches (every pair term is branch-free or if-converted) and no aggregates that escape, so the compiler
        // vectorises it, reading the neighbours' fields with unit stride from the columns that gather_transpose
        // writes from their records (not one hardware gather per field and pair).  Pairs beyond both kernels
        // (q >= R) and coincident particles contribute exactly zero through F = 0 and 1/r := 0; `inside` masks v_sig
        // and the count.
        const neighbours::ListParts parts = list.parts(a);
        const neighbours::list_index_t *nb1 = parts.first, *nb2 = parts.second;
        const std::size_t n1 = parts.n1, n2 = parts.n2;
        const std::size_t count = n1 + n2;
        const std::size_t stride = (count + 7) / 8 * 8;
        if (scratch.size() < columns * stride) scratch.resize(columns * stride);
        Real* col[columns];
        for (std::size_t c = 0; c < columns; ++c) col[c] = scratch.data() + c * stride;
        // the records as columns, part by part: the second part's columns start at n1 and overwrite the first part's
        // padding; its own padding reaches n1 + roundup8(n2) - 1 < stride + 8, and the lanes up to stride - 1 that
        // it leaves (when n1 + roundup8(n2) < stride) repeat the last neighbour
        const std::size_t field_stride = stride + 8;
        if (nb_fields.size() < Rec::fields * field_stride) nb_fields.resize(Rec::fields * field_stride);
        Real* f[Rec::fields];  // f[field][j]: field of neighbour j
        for (std::size_t c = 0; c < Rec::fields; ++c) f[c] = nb_fields.data() + c * field_stride;
        simd::gather_transpose<Rec::fields>(records, Rec::stride, nb1, n1, f);
        if (n2 > 0) {
            Real* f2[Rec::fields];
            for (std::size_t c = 0; c < Rec::fields; ++c) f2[c] = f[c] + n1;
            simd::gather_transpose<Rec::fields>(records, Rec::stride, nb2, n2, f2);
            for (std::size_t j = n1 + (n2 + 7) / 8 * 8; j < stride; ++j)
                for (std::size_t c = 0; c < Rec::fields; ++c) f[c][j] = f[c][count - 1];
        }
        if (slot + 1 < n) {  // the next particle's neighbour records, towards L1, while this one computes
            const neighbours::ListParts next = list.parts(order ? order[slot + 1] : slot + 1);
            auto touch = [&](const neighbours::list_index_t* part, std::size_t len) {
                for (std::size_t k = 0; k < len; ++k) {
                    const Real* r = records + static_cast<std::size_t>(part[k]) * Rec::stride;
                    for (std::size_t o = 0; o < Rec::stride; o += 8) __builtin_prefetch(r + o);
                }
            };
            touch(next.first, next.n1);
            touch(next.second, next.n2);
        }
        // The loop runs to the padded length (a multiple of 8, no scalar remainder): the lanes past count repeat
        // records of real neighbours (from gather_transpose, or the last one) and the sums leave them out.
        SPMHD_IVDEP
        for (std::size_t j = 0; j < stride; ++j) {
            const std::size_t jn = j < count ? j : count - 1;  // (only for the pair terms that read Pair::b)
            const index_t b = jn < n1 ? nb1[jn] : nb2[jn - n1];
            // a's fields per lane, element by element (an aggregate copy of the Eigen members would block the
            // vectoriser's scalar replacement)
            Pair<Dim, VDim, Real> q;
            q.a = p.a; q.h_a = p.h_a; q.rho_a = p.rho_a; q.Omega_a = p.Omega_a; q.P_a = p.P_a; q.cs_a = p.cs_a;
            q.u_a = p.u_a; q.alpha_a = p.alpha_a; q.alphaB_a = p.alphaB_a; q.alphaB_b = 0;
            q.inv_OmRho_a = p.inv_OmRho_a; q.inv_rho_a = p.inv_rho_a;
            for (int k = 0; k < VDim; ++k) { q.B_a[k] = p.B_a[k]; q.B_b[k] = 0; }
            Rates<VDim, Real> rj;
            for (int k = 0; k < VDim; ++k) { rj.dv[k] = 0; rj.dBevol[k] = 0; }
            rj.du = 0; rj.vsig = 0; rj.switch_sum = 0;
            Vec<Dim, Real> d;
            for (int k = 0; k < Dim; ++k) {
                d[k] = minimum_image_select(xa[k] - f[Rec::x + k][j], L[k], half_L[k]);
            }
            // 1/r = r/r^2 below: the division by r^2 runs beside the square root, not after it (force phase -3% at
            // 64^3), and the fast speeds' inner roots take r^2 and B.r (detail::fast_speed), so that they wait for
            // neither: shorter chains of latencies.  (r^2 below the smallest normal number, ~1e-308, counts as
            // coincident: 1/r^2 would overflow.)
            const Real r2 = d.squaredNorm();
            const Real r = std::sqrt(r2);
            const Real inv_r2 = r2 >= std::numeric_limits<Real>::min() ? Real(1) / r2 : Real(0);
            q.b = b;
            const Real hinv_b = f[Rec::hinv][j];
            q.h_b = Real(1) / hinv_b;  // (for the pair terms that read it; none of ours does, so it is not computed)
            const bool inside = ((r < Rha) | (r * hinv_b < R)) & (r > 0);
            const Real rinv = r * inv_r2;
            q.r = r;
            q.rhat = d * rinv;
            for (int k = 0; k < VDim; ++k) q.v_ab[k] = va[k] - f[Rec::v + k][j];
            q.vdotr = q.v_ab.template head<Dim>().dot(q.rhat);
            q.Fa = kernel::dw_dr_hinv<K, Dim>(r, hinv_a);
            q.Fb = kernel::dw_dr_hinv<K, Dim>(r, hinv_b);
            q.Wa = kernel::w_hinv<K, Dim>(r, hinv_a);
            const Real m_signed = f[Rec::m][j];  // (the sign of div v_b)
            q.m_b = std::abs(m_signed);
            q.divv_sign_b = std::copysign(Real(1), m_signed);
            q.rho_b = f[Rec::rho][j]; q.Omega_b = f[Rec::omega][j];
            q.u_b = f[Rec::u][j]; q.alpha_b = Rec::alpha_of(f, j);
            [[maybe_unused]] Real cs2_b;
            if constexpr (Rec::derived) {
                q.P_b = phys.eos.pressure(q.rho_b, q.u_b);
                cs2_b = phys.eos.sound_speed_squared(q.rho_b, q.u_b);
                q.cs_b = std::sqrt(cs2_b);  // (computed only where a pair term reads it)
            } else {
                q.P_b = f[Rec::P][j]; q.cs_b = f[Rec::cs][j];
                cs2_b = q.cs_b * q.cs_b;
            }
            q.inv_OmRho_b = Real(1) / (q.Omega_b * q.rho_b);  // as set_reciprocals()
            q.inv_rho_b = q.Omega_b * q.inv_OmRho_b;
            col[c_inside][j] = inside ? Real(1) : Real(0);

            const Real inv_OmRho2_b = q.inv_OmRho_b * q.inv_rho_b;
            [[maybe_unused]] const Real Pb_term = q.P_b * inv_OmRho2_b;
            if constexpr (Phys::magnetic) {
                for (int k = 0; k < VDim; ++k) q.B_b[k] = f[Rec::B + k][j];
                q.alphaB_b = Rec::alphaB_of(f, j);
                const Real Bad = q.B_a.template head<Dim>().dot(d), Bbd = q.B_b.template head<Dim>().dot(d);  // B.r
                const Real Ban = Bad * rinv, Bbn = Bbd * rinv;
                const Real Bb2 = q.B_b.squaredNorm();
                q.cf_a = detail::fast_speed(cs2_a, Ba2 * q.inv_rho_a, Bad, r2, rinv, q.inv_rho_a);
                q.cf_b = detail::fast_speed(cs2_b, Bb2 * q.inv_rho_b, Bbd, r2, rinv, q.inv_rho_b);
                const Real fa = q.Fa * inv_OmRho2_a, fb = q.Fb * inv_OmRho2_b;
                const Vec<VDim, Real> B_ab = q.B_a - q.B_b;
                // Maxwell stress S.rhat = -(P + B^2/2) rhat + B (B.rhat)
                rj.dv.template head<Dim>() -= q.m_b * ((q.P_a + Real(0.5) * Ba2) * fa + (q.P_b + Real(0.5) * Bb2) * fb) * q.rhat;
                if constexpr (Phys::borve_correction || clean == divb::Kind::powell)
                    // the stress's B (B.rhat) terms m_b [B_a (B_a.rhat) f_a + B_b (B_b.rhat) f_b] with the correction
                    // -B_a m_b [(B_a.rhat) f_a + (B_b.rhat) f_b]: the B_a (B_a.rhat) f_a terms cancel, which leaves
                    // m_b (B_b.rhat) f_b (B_b - B_a)
                    rj.dv -= (q.m_b * (Bbn * fb)) * B_ab;
                else
                    rj.dv += q.m_b * (Ban * fa * q.B_a + Bbn * fb * q.B_b);
                if constexpr (!Phys::euler_potentials) rj.dBevol -= q.m_b * Ban * fa * q.v_ab;
                if constexpr (Phys::nonideal_in_force_loop) {  // d(B/rho)/dt = -sum_b m_b [ (rhat x D_a) f_a + (rhat x D_b) f_b ]
                    Vec<3, Real> Db;
                    for (int k = 0; k < 3; ++k) Db[k] = f[Rec::D + k][j];
                    rj.dBevol += nonideal::induction_pair<Dim>(q.rhat, q.m_b, fa, fb, Da, Db).template head<VDim>();
                }
                if constexpr (clean == divb::Kind::constrained || varspeed) {  // Tricco & Price 2012, eq. 25
                    const Real psi_b = f[Rec::psi][j];
                    rj.dBevol.template head<Dim>() -= q.m_b * (psi_a * fa + psi_b * fb) * q.rhat;
                } else if constexpr (clean == divb::Kind::dedner) {
                    const Vec<Dim, Real> g = q.m_b * (psi_a - f[Rec::psi][j]) * q.Fa * q.rhat;
                    col[c_gp0][j] = g[0];
                    if constexpr (Dim > 1) col[c_gp0 + 1][j] = g[std::min(1, Dim - 1)];
                    if constexpr (Dim > 2) col[c_gp0 + 2][j] = g[std::min(2, Dim - 1)];
                }
                // the field gradient sum_b m_b F_a (B_a - B_b) rhat^T (and div B, its trace) as the products of two
                // factor columns, m_b F_a (B_a - B_b) and rhat, summed after the loop: 6 columns instead of 10
                const Real wB = q.m_b * q.Fa;
                for (int i = 0; i < VDim; ++i) col[c_wB + static_cast<std::size_t>(i)][j] = wB * B_ab[i];
                for (int k = 0; k < Dim; ++k) col[c_rhat + static_cast<std::size_t>(k)][j] = q.rhat[k];
            } else {
                q.cf_a = q.cs_a;
                q.cf_b = q.cs_b;
                rj.dv.template head<Dim>() -= q.m_b * (Pa_term * q.Fa + Pb_term * q.Fb) * q.rhat;
            }
            rj.du += Pa_term * q.m_b * q.vdotr * q.Fa;
            const Real vs = std::max(q.cf_a, q.cf_b) + Real(2) * std::max(Real(0), -q.vdotr);
            col[c_vsig][j] = inside ? vs : Real(0);

            std::apply([&](const auto&... term) {
                ([&] {
                    using T = std::remove_cvref_t<decltype(term)>;
                    if constexpr (std::is_same_v<typename T::category, tag::dissipation>) term.pair(q, rj);
                }(), ...);
            }, terms);
            for (int k = 0; k < VDim; ++k) col[c_dv + static_cast<std::size_t>(k)][j] = rj.dv[k];
            col[c_du][j] = rj.du;
            col[c_switch][j] = rj.switch_sum;
            if constexpr (Phys::magnetic)
                for (int k = 0; k < VDim; ++k) col[c_dB + static_cast<std::size_t>(k)][j] = rj.dBevol[k];
        }
        Real total[summed];
        simd::column_sums(col, summed, count, total);
        auto sum = [&](std::size_t c) { return total[c]; };
        npairs += static_cast<std::size_t>(sum(c_inside));
        for (int k = 0; k < VDim; ++k) rates.dv[k] = sum(c_dv + static_cast<std::size_t>(k));
        rates.du = sum(c_du);
        rates.vsig = std::max(rates.vsig, simd::column_max(col[c_vsig], count));
        rates.switch_sum = sum(c_switch);
        if constexpr (Phys::magnetic) {
            for (int k = 0; k < VDim; ++k) rates.dBevol[k] = sum(c_dB + static_cast<std::size_t>(k));
            if constexpr (clean == divb::Kind::dedner)
                for (int k = 0; k < Dim; ++k) gradpsi_sum[k] = sum(c_gp0 + static_cast<std::size_t>(k));
            Real gradB_total[VDim * Dim];  // (i, k) at i Dim + k
            simd::column_products(col + c_wB, VDim, col + c_rhat, Dim, count, gradB_total);
            for (int i = 0; i < VDim; ++i)
                for (int k = 0; k < Dim; ++k) gradB_sum(i, k) = gradB_total[i * Dim + k];
            divB_sum = gradB_sum.trace();  // sum_b m_b F_a (B_a - B_b).rhat
        }
        ps.a.row(a) = rates.dv.transpose().array();
        ps.du[a] = evolve_u ? rates.du : Real(0);
        ps.vsig[a] = rates.vsig;
        ps.switch_sum[a] = rates.switch_sum;
        if constexpr (Phys::magnetic) {
            const Real divB = -divB_sum / (p.Omega_a * p.rho_a);
            if constexpr (clean == divb::Kind::dedner)  // dB/dt = -grad psi (difference operator): d(B/rho)/dt -= grad psi/rho
                rates.dBevol.template head<Dim>() += gradpsi_sum / (p.Omega_a * p.rho_a * p.rho_a);
            if constexpr (clean == divb::Kind::powell)  // induction source -v div B
                rates.dBevol -= va * divB / p.rho_a;
            if constexpr (Phys::nonideal_in_force_loop && evolve_u)  // Ohmic and ambipolar heating D.J/rho >= 0 (Hall adds none)
                ps.du[a] += nonideal::heating(Vec<3, Real>(ps.D.row(a).transpose().matrix()),
                                              Vec<3, Real>(ps.J.row(a).transpose().matrix()), p.rho_a);
            ps.dBevol.row(a) = rates.dBevol.transpose().array();
            ps.divB[a] = divB;
            ps.gradB[a] = gradB_sum.norm() / (p.Omega_a * p.rho_a);
            if constexpr (clean == divb::Kind::dedner || clean == divb::Kind::constrained || varspeed) {
                const Real c = ps.ch[a];
                const Real inv_tau = Real(phys.divb().sigma) * c / p.h_a;
                if constexpr (varspeed)  // Tricco, Price & Bate 2016, eq. 17
                    ps.dpsi[a] = -c * divB - ps.psi[a] * (Real(0.5) * ps.divv[a] + inv_tau);
                else if constexpr (clean == divb::Kind::constrained)  // Tricco & Price 2012: the -psi div v/2 term
                    ps.dpsi[a] = -c * c * divB - ps.psi[a] * (Real(0.5) * ps.divv[a] + inv_tau);  // keeps E conserved
                else                                                    // as rho changes
                    ps.dpsi[a] = -c * c * divB - ps.psi[a] * inv_tau;  // Dedner et al. 2002 as in Price & Monaghan 2005
            }
        }
    }
    }  // omp parallel
    return ForceStats{npairs};
}

}  // namespace spmhd::hydro

#if defined(__clang__)
#pragma clang diagnostic pop
#endif
