// SPDX-License-Identifier: MIT
// The EquationOfState concept and the Thermo result {P, cs}, plus explain() for readable errors.
#pragma once

#include <concepts>
#include <type_traits>

/// \file
/// An equation of state E models EquationOfState<E, Real> when
///   e.evaluate(rho, u)   on a const E, returns Thermo<Real>{P, cs} for density rho and specific
///                        internal energy u (u is ignored by barotropic laws);
///   E::evolves_energy    a `static constexpr bool`: true when u is an evolved variable (the solver
///                        integrates du/dt), false for barotropic laws P = P(rho).
/// Guarantees expected of every model: evaluate is noexcept, allocation-free and templated on the
/// floating type (float or double); parameters are plain members checked by a `validate()` member
/// that throws std::invalid_argument naming the parameter and its value.

namespace spmhd::eos {

/// Pressure and sound speed at one particle.
template <class Real>
struct Thermo {
    Real P;   ///< pressure
    Real cs;  ///< sound speed, cs^2 = (dP/drho) at constant entropy
};

template <class E, class Real = double>
concept EquationOfState = requires(const E& e, Real rho, Real u) {
    { e.evaluate(rho, u) } -> std::same_as<Thermo<Real>>;
    { E::evolves_energy } -> std::convertible_to<bool>;
    typename std::bool_constant<E::evolves_energy>;  // a constant expression
};

/// An equation of state whose P and cs^2 are a few multiplications of (rho, u), so that the force loop computes them
/// per neighbour from rho and u instead of reading them (the MHD neighbour record then fits two cache lines):
///   e.pressure(rho, u)             P, bitwise the same as evaluate(rho, u).P;
///   e.sound_speed_squared(rho, u)  cs^2, with evaluate(rho, u).cs bitwise the same as its square root.
template <class E, class Real = double>
concept PressureFromEnergy = EquationOfState<E, Real> && requires(const E& e, Real rho, Real u) {
    { e.pressure(rho, u) } -> std::same_as<Real>;
    { e.sound_speed_squared(rho, u) } -> std::same_as<Real>;
};

/// Names what E lacks to be an EquationOfState<E, Real>; one sentence per missing member.
template <class E, class Real = double>
constexpr bool explain() {
    static_assert(
        requires(const E& e, Real rho, Real u) { e.evaluate(rho, u); },
        "eos: needs `template <class T> Thermo<T> evaluate(T rho, T u) const noexcept`");
    static_assert(
        !requires(const E& e, Real rho, Real u) { e.evaluate(rho, u); } ||
            requires(const E& e, Real rho, Real u) {
                { e.evaluate(rho, u) } -> std::same_as<Thermo<Real>>;
            },
        "eos: `evaluate(rho, u)` must return Thermo<Real> with Real the type of rho and u");
    static_assert(
        requires { E::evolves_energy; },
        "eos: needs `static constexpr bool evolves_energy` (true if u is evolved, false if barotropic)");
    static_assert(
        !requires { E::evolves_energy; } || requires { typename std::bool_constant<E::evolves_energy>; },
        "eos: `evolves_energy` must be a static constexpr bool");
    return true;
}

}  // namespace spmhd::eos
