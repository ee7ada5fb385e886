// SPDX-License-Identifier: MIT
// Unit tests for the equations of state: P and cs values, cs^2 = (dP/drho)_s, continuity, validate().
#include <catch2/catch.hpp>

#include "support/fpe.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "spmhd/eos.hpp"

using namespace spmhd::eos;

namespace {

// Central difference of P along rho, for a law whose adiabat is given by u(rho) (ignored if barotropic).
template <class E, class U>
double dp_drho(const E& e, double rho, U&& u_of_rho) {
    const double d = 1e-6 * rho;
    return (e.evaluate(rho + d, u_of_rho(rho + d)).P - e.evaluate(rho - d, u_of_rho(rho - d)).P) / (2.0 * d);
}

template <class E>
void require_throws_naming(const E& e, const std::string& name) {
    try {
        e.validate();
        FAIL("validate() did not throw for bad " << name);
    } catch (const std::invalid_argument& ex) {
        INFO("message: " << ex.what());
        CHECK(std::string(ex.what()).find(name) != std::string::npos);
    }
}

}  // namespace

TEST_CASE("concept and evolves_energy", "[eos]") {
    STATIC_REQUIRE(EquationOfState<IdealGas> && EquationOfState<Isothermal, float>);
    STATIC_REQUIRE(EquationOfState<Polytropic> && EquationOfState<Barotropic, float>);
    STATIC_REQUIRE(!EquationOfState<int>);
    STATIC_REQUIRE(explain<IdealGas>() && explain<Barotropic, float>());
    STATIC_REQUIRE(IdealGas::evolves_energy);
    STATIC_REQUIRE(!Isothermal::evolves_energy && !Polytropic::evolves_energy && !Barotropic::evolves_energy);
}

TEST_CASE("ideal gas", "[eos]") {
    const IdealGas e{1.4};
    const auto th = e.evaluate(2.0, 3.0);
    CHECK(th.P == Approx(0.4 * 2.0 * 3.0));
    CHECK(th.cs == Approx(std::sqrt(1.4 * 0.4 * 3.0)));
    CHECK(e.energy(2.0, th.P) == Approx(3.0));
    // Along an adiabat u = u0 (rho/rho0)^(gamma - 1), cs^2 = (dP/drho)_s.
    for (const double g : {1.1, 1.4, 5.0 / 3.0, 2.0}) {
        const IdealGas eg{g};
        auto adiabat = [g](double rho) { return 1.7 * std::pow(rho / 0.9, g - 1.0); };
        for (const double rho : {1e-3, 0.5, 0.9, 7.0, 1e4}) {
            const double cs = eg.evaluate(rho, adiabat(rho)).cs;
            CHECK(cs * cs == Approx(dp_drho(eg, rho, adiabat)).epsilon(1e-8));
        }
    }
    const auto thf = e.evaluate(2.0f, 3.0f);
    CHECK(thf.P == Approx(2.4f));
    // PressureFromEnergy: the force loop's P and cs^2 are evaluate's, to the bit
    STATIC_REQUIRE(PressureFromEnergy<IdealGas> && !PressureFromEnergy<Isothermal> && !PressureFromEnergy<Polytropic>);
    for (const double g : {1.1, 1.4, 5.0 / 3.0, 2.0})
        for (const double rho : {1e-3, 0.37, 1.0, 7.0, 1e4})
            for (const double u : {0.0, 1e-5, 0.33, 1.5, 1e3}) {
                const IdealGas eg{g};
                const auto t = eg.evaluate(rho, u);
                CHECK(eg.pressure(rho, u) == t.P);
                CHECK(std::sqrt(eg.sound_speed_squared(rho, u)) == t.cs);
                CHECK(eg.sound_speed_squared(rho, u) == Approx(g * t.P / rho).epsilon(1e-14).margin(1e-300));
            }
    CHECK_NOTHROW(IdealGas{}.validate());
    require_throws_naming(IdealGas{1.0}, "gamma");
    require_throws_naming(IdealGas{0.5}, "gamma");
    {
        const spmhd::test::FpeTrapsOff no_traps;  // a NaN parameter on purpose (its comparison raises FE_INVALID)
        require_throws_naming(IdealGas{std::nan("")}, "gamma");
    }
}

TEST_CASE("isothermal", "[eos]") {
    const Isothermal e{0.3};
    const auto th = e.evaluate(5.0, 123.0);
    CHECK(th.P == Approx(0.09 * 5.0));
    CHECK(th.cs == Approx(0.3));
    CHECK(e.evaluate(5.0, 0.0).P == th.P);  // u is ignored
    for (const double rho : {1e-4, 1.0, 1e3}) {
        auto any_u = [](double) { return 0.0; };
        CHECK(th.cs * th.cs == Approx(dp_drho(e, rho, any_u)).epsilon(1e-8));
    }
    CHECK_NOTHROW(Isothermal{}.validate());
    require_throws_naming(Isothermal{0.0}, "cs");
    require_throws_naming(Isothermal{-1.0}, "cs");
}

TEST_CASE("polytropic", "[eos]") {
    const Polytropic e{2.5, 5.0 / 3.0};
    const auto th = e.evaluate(8.0, 0.0);
    CHECK(th.P == Approx(2.5 * 32.0));
    CHECK(th.cs == Approx(std::sqrt(5.0 / 3.0 * 80.0 / 8.0)));
    CHECK(e.evaluate(0.0, 0.0).cs == 0.0);
    for (const double g : {1.0, 1.2, 5.0 / 3.0, 3.0}) {
        const Polytropic eg{0.7, g};
        auto any_u = [](double) { return 0.0; };
        for (const double rho : {1e-3, 1.0, 42.0}) {
            const double cs = eg.evaluate(rho, 0.0).cs;
            CHECK(cs * cs == Approx(dp_drho(eg, rho, any_u)).epsilon(1e-8));
        }
    }
    CHECK_NOTHROW(Polytropic{}.validate());
    require_throws_naming(Polytropic{0.0, 1.4}, "K");
    require_throws_naming(Polytropic{1.0, 0.9}, "gamma");
}

TEST_CASE("barotropic", "[eos]") {
    const Barotropic e{};  // defaults: cs0 = 1, rho_crit = 1, 1e4, 1e11; gamma = 1.4, 1.1, 5/3
    auto any_u = [](double) { return 0.0; };
    SECTION("segments") {
        CHECK(e.evaluate(0.5, 0.0).P == Approx(0.5));
        CHECK(e.evaluate(0.5, 0.0).cs == Approx(1.0));
        CHECK(e.evaluate(100.0, 0.0).P == Approx(std::pow(100.0, 1.4)));
        const double P2 = std::pow(1e4, 1.4);
        CHECK(e.evaluate(1e6, 0.0).P == Approx(P2 * std::pow(1e2, 1.1)));
        const double P3 = P2 * std::pow(1e7, 1.1);
        CHECK(e.evaluate(1e12, 0.0).P == Approx(P3 * std::pow(10.0, 5.0 / 3.0)));
    }
    SECTION("continuity at each threshold") {
        for (const double rc : {e.rho_crit1, e.rho_crit2, e.rho_crit3}) {
            INFO("rho_crit = " << rc);
            const double below = e.evaluate(rc * (1.0 - 1e-12), 0.0).P;
            const double above = e.evaluate(rc * (1.0 + 1e-12), 0.0).P;
            const double at = e.evaluate(rc, 0.0).P;
            CHECK(std::abs(above - below) <= 1e-10 * at);
        }
    }
    SECTION("cs^2 = dP/drho inside each segment") {
        for (const double rho : {1e-3, 0.5, 3.0, 5e3, 2e4, 1e8, 5e10, 2e11, 1e15}) {
            INFO("rho = " << rho);
            const double cs = e.evaluate(rho, 0.0).cs;
            CHECK(cs * cs == Approx(dp_drho(e, rho, any_u)).epsilon(1e-7));
        }
    }
    SECTION("float") {
        CHECK(e.evaluate(100.0f, 0.0f).P == Approx(std::pow(100.0, 1.4)).epsilon(1e-5));
    }
    SECTION("validate") {
        CHECK_NOTHROW(e.validate());
        Barotropic b;
        b.cs0 = 0.0;
        require_throws_naming(b, "cs0");
        b = {};
        b.rho_crit1 = -1.0;
        require_throws_naming(b, "rho_crit1");
        b = {};
        b.rho_crit2 = 0.5;
        require_throws_naming(b, "rho_crit2");
        b = {};
        b.rho_crit3 = b.rho_crit2;
        require_throws_naming(b, "rho_crit3");
        b = {};
        b.gamma2 = 0.5;
        require_throws_naming(b, "gamma2");
    }
}
