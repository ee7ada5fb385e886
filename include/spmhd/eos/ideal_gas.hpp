// SPDX-License-Identifier: MIT
// Adiabatic ideal-gas equation of state, P = (gamma - 1) rho u.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "spmhd/eos/concepts.hpp"

namespace spmhd::eos {

/// Ideal gas with adiabatic index gamma (default 5/3, monatomic):
///   P = (gamma - 1) rho u,   cs = sqrt(gamma P / rho) = sqrt(gamma (gamma - 1) u).
/// u is evolved by the energy equation (e.g. Price 2012, JCP 231, 759).
struct IdealGas {
    double gamma = 5.0 / 3.0;

    static constexpr bool evolves_energy = true;

    template <class T>
    Thermo<T> evaluate(T rho, T u) const noexcept {
        return {pressure(rho, u), std::sqrt(sound_speed_squared(rho, u))};
    }
    /// P = (gamma - 1) rho u (PressureFromEnergy: the force loop's own evaluation, the same bits as evaluate's).
    template <class T>
    T pressure(T rho, T u) const noexcept {
        return (T(gamma) - T(1)) * rho * u;
    }
    /// cs^2 = gamma (gamma - 1) u.
    template <class T>
    T sound_speed_squared(T /*rho*/, T u) const noexcept {
        return T(gamma) * (T(gamma) - T(1)) * u;
    }

    /// Specific internal energy for a given pressure: u = P / ((gamma - 1) rho).
    template <class T>
    T energy(T rho, T P) const noexcept {
        return P / ((T(gamma) - T(1)) * rho);
    }

    /// Throws std::invalid_argument unless gamma > 1.
    void validate() const {
        if (!(gamma > 1.0))
            throw std::invalid_argument("IdealGas: gamma must be > 1, got gamma = " + std::to_string(gamma));
    }
};

static_assert(EquationOfState<IdealGas> && EquationOfState<IdealGas, float>);
static_assert(PressureFromEnergy<IdealGas> && PressureFromEnergy<IdealGas, float>);

}  // namespace spmhd::eos
