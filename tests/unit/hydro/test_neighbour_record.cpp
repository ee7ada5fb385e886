// SPDX-License-Identifier: MIT
// The force loop's neighbour record (hydro/neighbour_record.hpp): the switches alpha and alpha_B packed into one
// number, rounded to 32 bits each, and given back exactly as rounded; the record layouts (16 numbers for MHD with the
// ideal gas, no two fields in one slot); and the same rates whether P and c_s are read from the record or computed
// from rho and u in the pair loop.
#include <catch2/catch.hpp>

#include <spmhd/spmhd.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <vector>

namespace {
namespace d = spmhd::hydro::detail;
using K = spmhd::kernel::CubicSpline;

/// The ideal gas without eos::PressureFromEnergy: the force loop then reads P and c_s from the record.
struct OpaqueIdealGas {
    double gamma = 5.0 / 3.0;
    static constexpr bool evolves_energy = true;
    template <class T>
    spmhd::eos::Thermo<T> evaluate(T rho, T u) const noexcept { return spmhd::eos::IdealGas{gamma}.evaluate(rho, u); }
    template <class T>
    T energy(T rho, T P) const noexcept { return spmhd::eos::IdealGas{gamma}.energy(rho, P); }
    void validate() const { spmhd::eos::IdealGas{gamma}.validate(); }
};
static_assert(spmhd::eos::EquationOfState<OpaqueIdealGas> && !spmhd::eos::PressureFromEnergy<OpaqueIdealGas>);

template <class E>
using Dissipative = spmhd::MHD<2, K, E, spmhd::dissipation::Viscosity<spmhd::switches::CullenDehnen>,
                               spmhd::dissipation::Conductivity,
                               spmhd::dissipation::Resistivity<spmhd::resistivity::TriccoPrice>,
                               spmhd::divb::ConstrainedVariableSpeed>;
using Mhd3 = spmhd::MHD<3, K, spmhd::eos::IdealGas, spmhd::dissipation::Viscosity<spmhd::switches::CullenDehnen>,
                        spmhd::dissipation::Conductivity,
                        spmhd::dissipation::Resistivity<spmhd::resistivity::TriccoPrice>,
                        spmhd::divb::ConstrainedVariableSpeed>;
using Mhd3Opaque = spmhd::MHD<3, K, OpaqueIdealGas, spmhd::dissipation::Viscosity<spmhd::switches::CullenDehnen>,
                              spmhd::divb::ConstrainedVariableSpeed>;
using Hydro3 = spmhd::Hydro<3, K, spmhd::eos::IdealGas, spmhd::dissipation::Viscosity<spmhd::switches::CullenDehnen>,
                            spmhd::dissipation::Conductivity>;
using NonIdeal3 = spmhd::MHD<3, K, spmhd::eos::IdealGas, spmhd::divb::ConstrainedVariableSpeed,
                             spmhd::nonideal::Ohmic<>>;

/// The slots a layout uses, each once and below `fields`.
template <class Rec, bool magnetic, bool nonideal>
void require_distinct_slots() {
    std::vector<std::size_t> used = {Rec::x, Rec::x + 1, Rec::x + 2, Rec::hinv, Rec::v, Rec::v + 1, Rec::v + 2,
                                     Rec::m, Rec::rho, Rec::omega, Rec::u, Rec::alpha};
    if (!Rec::derived) used.insert(used.end(), {Rec::P, Rec::cs});
    if (magnetic) {
        used.insert(used.end(), {Rec::B, Rec::B + 1, Rec::B + 2, Rec::psi});
        if (!Rec::packed) used.push_back(Rec::alphaB);
    }
    if (nonideal) used.insert(used.end(), {Rec::D, Rec::D + 1, Rec::D + 2});
    const std::set<std::size_t> distinct(used.begin(), used.end());
    CHECK(distinct.size() == used.size());
    CHECK(used.size() == Rec::fields);
    CHECK(*distinct.rbegin() < Rec::fields);
}
}  // namespace

TEST_CASE("the packed switches give back alpha and alpha_B rounded to 32 bits, both exactly", "[hydro][record]") {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> alpha(0.0, 2.0), alphaB(0.0, 1.0);
    std::vector<std::pair<double, double>> cases = {{0.0, 0.0}, {1.0, 0.0}, {0.0, 1.0}, {0.5, 0.25}, {2.0, 1.0},
                                                    {0.1, 0.1}, {1e-300, 3e-310}};
    for (int i = 0; i < 2000; ++i) cases.emplace_back(alpha(rng), alphaB(rng));
    double worst = 0;
    for (const auto& [a, b] : cases) {
        const double word = d::pack_switches(a, b);
        const double ra = d::round_to_32_bits(a), rb = d::round_to_32_bits(b);
        REQUIRE(std::bit_cast<std::uint64_t>(d::unpacked_alpha(word)) == std::bit_cast<std::uint64_t>(ra));
        REQUIRE(std::bit_cast<std::uint64_t>(d::unpacked_alphaB(word)) == std::bit_cast<std::uint64_t>(rb));
        // a rounded value keeps only its leading 32 bits and rounds again to itself
        REQUIRE((std::bit_cast<std::uint64_t>(ra) & 0xFFFFFFFFu) == 0);
        REQUIRE(d::round_to_32_bits(ra) == ra);
        for (const auto& [x, r] : {std::pair{a, ra}, std::pair{b, rb}})
            if (x >= 1e-300) worst = std::max(worst, std::abs(r - x) / x);  // (normal numbers: 20 bits of mantissa)
    }
    CHECK(worst <= std::ldexp(1.0, -21));
    CHECK(worst > std::ldexp(1.0, -23));  // it does round: the 32 bits dropped are not all kept somewhere
}

TEST_CASE("neighbour record layouts: 16 numbers for MHD with the ideal gas, each field in its own slot",
          "[hydro][record]") {
    using Rec = d::NeighbourRecord<Mhd3, double>;
    STATIC_REQUIRE(Rec::derived);
    STATIC_REQUIRE(Rec::packed);
    STATIC_REQUIRE(Rec::fields == 16);
    STATIC_REQUIRE(Rec::stride == 16);  // two cache lines
    require_distinct_slots<Rec, true, false>();

    using Opaque = d::NeighbourRecord<Mhd3Opaque, double>;  // P and c_s read from the record
    STATIC_REQUIRE(!Opaque::derived);
    STATIC_REQUIRE(Opaque::fields == 18);
    require_distinct_slots<Opaque, true, false>();

    using Single = d::NeighbourRecord<Mhd3, float>;  // no packing in single precision
    STATIC_REQUIRE(!Single::packed);
    STATIC_REQUIRE(Single::fields == 17);
    require_distinct_slots<Single, true, false>();

    using HydroRec = d::NeighbourRecord<Hydro3, double>;
    STATIC_REQUIRE(!HydroRec::derived);
    STATIC_REQUIRE(HydroRec::fields == 14);
    require_distinct_slots<HydroRec, false, false>();

    using NonIdealRec = d::NeighbourRecord<NonIdeal3, double>;
    STATIC_REQUIRE(NonIdealRec::fields == 19);
    require_distinct_slots<NonIdealRec, true, true>();
}

TEST_CASE("a neighbour record holds the mass with the sign of div v and the switches as the pair loop reads them",
          "[hydro][record]") {
    auto sys = spmhd::setup::orszag_tang(Dissipative<spmhd::eos::IdealGas>{}, 12);
    auto& ps = sys.particles();
    using Rec = d::NeighbourRecord<Dissipative<spmhd::eos::IdealGas>, double>;
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    for (spmhd::index_t b = 0; b < ps.size(); ++b) {
        ps.divv[b] = b % 7 == 0 ? -0.0 : uni(rng);
        ps.alpha[b] = 1.0 + uni(rng);
        ps.alphaB[b] = 0.5 + 0.5 * uni(rng);
        ps.psi[b] = uni(rng), ps.ch[b] = 2.0 + uni(rng);
        double rec[Rec::stride];
        Rec::fill(ps, b, rec);
        double col[Rec::fields][1];
        const double* f[Rec::fields];
        for (std::size_t c = 0; c < Rec::fields; ++c) col[c][0] = rec[c], f[c] = col[c];
        REQUIRE(std::abs(rec[Rec::m]) == ps.m[b]);
        REQUIRE(std::signbit(rec[Rec::m]) == (ps.divv[b] < 0));  // (-0 counts as >= 0, as in Cullen & Dehnen's R)
        REQUIRE(Rec::alpha_of(f, 0) == Rec::own_switch(ps.alpha[b]));
        REQUIRE(Rec::alphaB_of(f, 0) == Rec::own_switch(ps.alphaB[b]));
        REQUIRE(rec[Rec::u] == ps.u[b]);
        // the force loop reads particle a's own fields from its record: the same numbers as its columns
        REQUIRE(Rec::record_alpha(rec) == Rec::own_switch(ps.alpha[b]));
        REQUIRE(Rec::record_alphaB(rec) == Rec::own_switch(ps.alphaB[b]));
        REQUIRE((rec[Rec::rho] == ps.rho[b] && rec[Rec::omega] == ps.omega[b]));
        for (int k = 0; k < 2; ++k)
            REQUIRE((rec[Rec::x + static_cast<std::size_t>(k)] == ps.x(b, k) &&
                     rec[Rec::v + static_cast<std::size_t>(k)] == ps.v(b, k) &&
                     rec[Rec::B + static_cast<std::size_t>(k)] == ps.B(b, k)));
        REQUIRE(rec[Rec::psi] == d::cleaning_psi<Dissipative<spmhd::eos::IdealGas>>(ps, b));
    }
}

TEST_CASE("the MHD rates are the same with P and c_s computed in the pair loop as with them read from the record",
          "[hydro][record][mhd]") {
    auto derived = spmhd::setup::orszag_tang(Dissipative<spmhd::eos::IdealGas>{}, 24);
    auto opaque = spmhd::setup::orszag_tang(Dissipative<OpaqueIdealGas>{}, 24);
    derived.compute_rates();
    opaque.compute_rates();
    const auto& p = derived.particles();
    const auto& q = opaque.particles();
    REQUIRE(p.size() == q.size());
    auto rel = [](const auto& x, const auto& y) {  // largest difference over the largest magnitude
        return (x - y).abs().maxCoeff() / std::max(x.abs().maxCoeff(), 1e-300);
    };
    // P and c_s are the same bits either way; c_s^2 in the fast speed differs in its last bit (c_s c_s against
    // gamma (gamma - 1) u): round-off
    CHECK(rel(p.a, q.a) < 1e-13);
    CHECK(rel(p.du, q.du) < 1e-13);
    CHECK(rel(p.dBevol, q.dBevol) < 1e-13);
    CHECK(rel(p.dpsi, q.dpsi) < 1e-13);
    CHECK(rel(p.vsig, q.vsig) < 1e-13);
    CHECK(p.a.abs().maxCoeff() > 0.1);  // (the rates are not trivially zero)
}
