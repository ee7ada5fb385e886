// SPDX-License-Identifier: MIT
// Code units and their cgs scaling: a unit of mass, length and time fixes every other unit, the magnetic field
// included (Gaussian).  Used for the /Units group and the per-dataset unit attributes of snapshots.
#pragma once

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

namespace spmhd::io {

/// Dimensions of a quantity as powers of the mass, length and time units.  Exponents may be half-integers
/// (the Gaussian magnetic field is M^1/2 L^-1/2 t^-1); `gaussian` adds the sqrt(4 pi) of B (see Units).
struct Dimensions {
    double mass = 0, length = 0, time = 0;
    bool gaussian = false;
};

namespace dimensions {
inline constexpr Dimensions none{0, 0, 0};
inline constexpr Dimensions mass{1, 0, 0};
inline constexpr Dimensions length{0, 1, 0};
inline constexpr Dimensions time{0, 0, 1};
inline constexpr Dimensions velocity{0, 1, -1};
inline constexpr Dimensions acceleration{0, 1, -2};
inline constexpr Dimensions specific_energy{0, 2, -2};  ///< u
inline constexpr Dimensions energy{1, 2, -2};
inline constexpr Dimensions rate{0, 0, -1};             ///< div v
inline constexpr Dimensions diffusivity{0, 2, -1};      ///< eta
/// Density in `dim` dimensions: a mass per length, area or volume.
constexpr Dimensions density(int dim = 3) { return {1, -double(dim), 0}; }
/// Pressure rho u in `dim` dimensions (M L^-1 t^-2 in 3D).
constexpr Dimensions pressure(int dim = 3) { return {1, 2 - double(dim), -2}; }
/// Gaussian magnetic field, B^2 ~ pressure (M^1/2 L^-1/2 t^-1 in 3D).
constexpr Dimensions magnetic(int dim = 3) { return {0.5, (2 - double(dim)) / 2, -1, true}; }
}  // namespace dimensions

/// The code's units in cgs.  The solver works in code units with mu_0 = 1 (magnetic pressure B^2/2), so
///   B_code^2 / 2 = P_code   and   P_gauss = B_gauss^2 / (8 pi)   give   B_gauss = sqrt(4 pi P_unit) B_code,
///   P_unit = M / (L t^2):   unit of B [G] = sqrt(4 pi M / L) / t.
/// Current: J = curl B has the unit of B / L (in code units; no separate current unit).
struct Units {
    double mass_cgs = 1;    ///< g
    double length_cgs = 1;  ///< cm
    double time_cgs = 1;    ///< s

    /// Units in which the gravitational constant is 1: t = sqrt(L^3 / (G M)).
    static Units gravitational(double mass_cgs, double length_cgs) {
        constexpr double G = 6.674e-8;  // cm^3 g^-1 s^-2 (CODATA 2018: 6.67430e-8)
        return {mass_cgs, length_cgs, std::sqrt(length_cgs * length_cgs * length_cgs / (G * mass_cgs))};
    }

    /// Conversion factor to cgs of a quantity with dimensions d (Gaussian for the magnetic field).
    double to_cgs(const Dimensions& d) const {
        const double f = std::pow(mass_cgs, d.mass) * std::pow(length_cgs, d.length) * std::pow(time_cgs, d.time);
        return d.gaussian ? std::sqrt(4 * std::numbers::pi) * f : f;
    }
    double velocity_cgs() const { return length_cgs / time_cgs; }
    double density_cgs() const { return to_cgs(dimensions::density()); }
    double pressure_cgs() const { return to_cgs(dimensions::pressure()); }
    double energy_cgs() const { return mass_cgs * velocity_cgs() * velocity_cgs(); }
    /// Gauss per code unit of B: sqrt(4 pi M / L) / t.
    double magnetic_cgs() const { return to_cgs(dimensions::magnetic()); }

    /// Throws std::invalid_argument unless every unit is finite and positive.
    void validate() const {
        auto bad = [](double x) { return !(x > 0) || !std::isfinite(x); };
        if (bad(mass_cgs) || bad(length_cgs) || bad(time_cgs))
            throw std::invalid_argument("spmhd::io::Units: mass, length and time units must be finite and > 0 (got " +
                                        std::to_string(mass_cgs) + " g, " + std::to_string(length_cgs) + " cm, " +
                                        std::to_string(time_cgs) + " s)");
    }
};

/// "cm s^-1"-style description of the cgs unit of d (SWIFT's "Expression for physical CGS units").
inline std::string cgs_expression(const Dimensions& d) {
    if (d.gaussian && d.mass == 0.5 && d.length == -0.5 && d.time == -1) return "G";
    std::string s = d.gaussian ? "(4 pi)^1/2" : "";
    const char* symbols[3] = {"g", "cm", "s"};
    const double powers[3] = {d.mass, d.length, d.time};
    for (int i = 0; i < 3; ++i) {
        if (powers[i] == 0) continue;
        char buf[32];
        if (powers[i] == 1) std::snprintf(buf, sizeof buf, "%s%s", s.empty() ? "" : " ", symbols[i]);
        else std::snprintf(buf, sizeof buf, "%s%s^%g", s.empty() ? "" : " ", symbols[i], powers[i]);
        s.append(buf);
    }
    return s.empty() ? "[ - ]" : s;
}

}  // namespace spmhd::io
