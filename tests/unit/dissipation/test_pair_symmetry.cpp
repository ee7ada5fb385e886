// SPDX-License-Identifier: MIT
// SWIFT-style pair consistency of the dissipation terms.  The force loop is in gather form: each particle calls
// term.pair() for its own side of a pair, so a pair interaction is two one-sided evaluations, (a, b) and (b, a).
// For random pair states (approaching and receding) they must make up one symmetric interaction:
//   momentum   m_a dv_a + m_b dv_b = 0
//   energy     m_a (v_a.dv_a + du_a) + m_b (v_b.dv_b + du_b) + m_a B_a.dBevol_a + m_b B_b.dBevol_b = 0
//              (E_mag = sum m rho (B/rho)^2/2 changes by sum m B.d(B/rho)/dt at fixed rho)
//   heat       m_a du_a + m_b du_b >= 0 for viscosity and resistivity; conduction only moves heat from hot to cold.
// Tolerance: 1e-13 of the largest single term (round-off of a few operations).
#include <catch2/catch.hpp>

#include <spmhd/spmhd.hpp>

#include <algorithm>
#include <cmath>
#include <random>

namespace {
namespace d = spmhd::dissipation;
constexpr int VDim = 3;

template <int Dim>
struct PairCase {
    spmhd::Pair<Dim, VDim> ab, ba;
    double m_a, m_b;
    spmhd::Vec<VDim> v_a, v_b;
};

/// A random pair: the view from a and the view from b of the same two particles.
template <int Dim>
PairCase<Dim> random_pair(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> uni(-1.0, 1.0), pos(0.2, 1.5);
    PairCase<Dim> c;
    spmhd::Vec<Dim> r;
    for (int k = 0; k < Dim; ++k) r[k] = uni(rng);
    const double dist = 0.1 * pos(rng);
    r = r.normalized() * dist;
    c.m_a = pos(rng);
    c.m_b = pos(rng);
    for (int k = 0; k < VDim; ++k) { c.v_a[k] = uni(rng); c.v_b[k] = uni(rng); }
    auto& p = c.ab;
    p.a = 0; p.b = 1;
    p.r = dist;
    p.rhat = r / dist;
    p.v_ab = c.v_a - c.v_b;
    p.vdotr = p.v_ab.template head<Dim>().dot(p.rhat);
    p.h_a = 0.1 * pos(rng); p.h_b = 0.1 * pos(rng);
    p.Fa = -pos(rng); p.Fb = -pos(rng);  // dW/dr <= 0 at h_a and at h_b
    p.Wa = pos(rng);
    p.m_b = c.m_b;
    p.rho_a = pos(rng); p.rho_b = pos(rng);
    p.Omega_a = 0.9 + 0.1 * pos(rng); p.Omega_b = 0.9 + 0.1 * pos(rng);
    p.u_a = pos(rng); p.u_b = pos(rng);
    p.P_a = 0.4 * p.rho_a * p.u_a; p.P_b = 0.4 * p.rho_b * p.u_b;
    p.cs_a = pos(rng); p.cs_b = pos(rng);
    p.cf_a = p.cs_a + pos(rng); p.cf_b = p.cs_b + pos(rng);
    p.alpha_a = pos(rng); p.alpha_b = pos(rng);
    p.alphaB_a = pos(rng); p.alphaB_b = pos(rng);
    p.divv_sign_b = uni(rng) < 0 ? -1.0 : 1.0;
    for (int k = 0; k < VDim; ++k) { p.B_a[k] = uni(rng); p.B_b[k] = uni(rng); }
    p.set_reciprocals();
    // the same pair seen from b: every a/b quantity swapped, rhat and v_ab reversed (so v_ab.rhat is unchanged)
    auto& q = c.ba;
    q = p;
    q.a = 1; q.b = 0;
    q.rhat = -p.rhat;
    q.v_ab = -p.v_ab;
    q.vdotr = q.v_ab.template head<Dim>().dot(q.rhat);
    std::swap(q.h_a, q.h_b); std::swap(q.Fa, q.Fb); q.m_b = c.m_a;
    std::swap(q.rho_a, q.rho_b); std::swap(q.Omega_a, q.Omega_b); std::swap(q.u_a, q.u_b); std::swap(q.P_a, q.P_b);
    std::swap(q.cs_a, q.cs_b); std::swap(q.cf_a, q.cf_b); std::swap(q.alpha_a, q.alpha_b);
    std::swap(q.alphaB_a, q.alphaB_b); std::swap(q.B_a, q.B_b);
    q.set_reciprocals();
    return c;
}

struct Balance {
    double momentum, energy, heat, scale;
};

template <class Term, int Dim>
Balance balance(const Term& term, const PairCase<Dim>& c) {
    spmhd::Rates<VDim> ra, rb;
    term.pair(c.ab, ra);
    term.pair(c.ba, rb);
    Balance out;
    out.momentum = (c.m_a * ra.dv + c.m_b * rb.dv).norm();
    const double ea = c.m_a * (c.v_a.dot(ra.dv) + ra.du + c.ab.B_a.dot(ra.dBevol));
    const double eb = c.m_b * (c.v_b.dot(rb.dv) + rb.du + c.ab.B_b.dot(rb.dBevol));
    out.energy = ea + eb;
    out.heat = c.m_a * ra.du + c.m_b * rb.du;
    out.scale = std::max({c.m_a * ra.dv.norm(), std::abs(ea), std::abs(eb), std::abs(c.m_a * ra.du), 1e-300});
    return out;
}

template <int Dim, class Term>
void check_term(const Term& term, bool heats) {
    std::mt19937_64 rng(42 + Dim);
    int approaching = 0, acting = 0;
    for (int i = 0; i < 500; ++i) {
        const auto c = random_pair<Dim>(rng);
        approaching += c.ab.vdotr < 0;
        const Balance bal = balance(term, c);
        acting += bal.scale > 1e-200;
        INFO("Dim " << Dim << ", pair " << i << ": v_ab.rhat = " << c.ab.vdotr << ", momentum " << bal.momentum
                    << ", energy " << bal.energy << ", heat " << bal.heat << ", scale " << bal.scale);
        CHECK(bal.momentum <= 1e-13 * bal.scale);
        CHECK(std::abs(bal.energy) <= 1e-13 * bal.scale);
        if (heats) CHECK(bal.heat >= -1e-13 * bal.scale);
    }
    CHECK(approaching > 100);  // both kinds of pair were drawn
    CHECK(acting > 100);       // and the term did act
}
}  // namespace

TEMPLATE_TEST_CASE_SIG("dissipation terms: two one-sided evaluations make one conservative pair interaction",
                       "[dissipation][pair]", ((int Dim), Dim), 1, 2, 3) {
    SECTION("viscosity (Monaghan 1997 signal-velocity form)") { check_term<Dim>(d::Viscosity<>{}, true); }
    SECTION("viscosity, transverse form") {
        check_term<Dim>(d::Viscosity<spmhd::switches::Constant, true>{}, true);
    }
    SECTION("conductivity") { check_term<Dim>(d::Conductivity{}, false); }
    SECTION("resistivity, |v x r| signal") { check_term<Dim>(d::Resistivity<>{}, true); }
    SECTION("resistivity, fast-speed signal") {
        check_term<Dim>(d::Resistivity<spmhd::resistivity::Constant, spmhd::resistivity::FastSpeed>{}, true);
    }
}

TEST_CASE("conductivity moves heat from hot to cold only", "[dissipation][pair]") {
    std::mt19937_64 rng(7);
    for (int i = 0; i < 200; ++i) {
        const auto c = random_pair<2>(rng);
        spmhd::Rates<VDim> ra;
        d::Conductivity{}.pair(c.ab, ra);
        INFO("u_a = " << c.ab.u_a << ", u_b = " << c.ab.u_b << ", du_a = " << ra.du);
        CHECK(ra.du * (c.ab.u_a - c.ab.u_b) <= 0);
    }
}
