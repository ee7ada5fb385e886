// SPDX-License-Identifier: MIT
// The steady, oblique, isothermal C-shock of ambipolar diffusion in the strong-coupling limit (Draine 1986;
// Mac Low et al. 1995; Wurster, Price & Ayliffe 2014, section 4.3): its semi-analytic profile from the steady
// 1D equations integrated with RK4, and a standing-shock set-up in the shock frame.
#pragma once

#include "spmhd/physics/system.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace spmhd::setup {

/// Shock frame, flow along +x, B = (Bx, By, 0), v = (vx, vy, 0), isothermal sound speed c, mu_0 = 1.  Steady
/// 1D single-fluid equations (the ion inertia and pressure neglected: strong coupling, Wurster, Price &
/// Ayliffe 2014, section 2), with F = rho0 v0 the mass flux:
///   mass          rho vx = F
///   x-momentum    F vx + c^2 rho + By^2/2 = F v0 + c^2 rho0 + By0^2/2 = Pi   (Bx is constant: div B = 0)
///   y-momentum    F vy - Bx By = -Bx By0                  => vy = Bx (By - By0) / F
///   induction     d_t By = -d_x (vx By - vy Bx - D_z) = 0 => vx By - vy Bx - D_z = v0 By0 (uniform E_z).
/// With J = (0, 0, By') perpendicular to B, D = -eta_A (J x Bhat) x Bhat = eta_A J, so D_z = eta_A dBy/dx and
///   dBy/dx = [vx(By) By - Bx^2 (By - By0)/F - v0 By0] / eta_A(rho, |B|),
/// eta_A = |B|^2 / (rho gamma_AD rho_i), rho_i = C rho^exponent (nonideal::AmbipolarIonDensity).  vx(By) is
/// the supersonic root of F vx^2 - (Pi - By^2/2) vx + c^2 F = 0.  The upstream state is a fixed point; near
/// it the numerator grows as (v0 - v_A,x^2/v0 - v_A,y^2/(v0 (1 - c^2/v0^2))) (By - By0) > 0 for a
/// super-Alfvenic inflow, so a small perturbation integrated in +x grows into the shock and ends at the
/// downstream fixed point (the other zero of the numerator).  A continuous (C-type) solution needs vx to stay
/// supersonic (a real root all the way); otherwise the shock needs a viscous J-type subshock and the
/// constructor throws.
struct CShock {
    double rho0 = 1.0, v0 = 5.0;          ///< upstream density and shock-frame inflow speed (M_A = v0 / v_A)
    double B0 = 1.0;                      ///< upstream |B| (v_A = 1)
    double theta = std::numbers::pi / 4;  ///< angle of the upstream field to the shock normal
    double cs = 0.1;                      ///< isothermal sound speed
    double gamma_AD = 1.0, C = 1.0, exponent = 0.5;  ///< eta_A = B^2 / (rho gamma_AD C rho^exponent)

    double Bx() const { return B0 * std::cos(theta); }
    double By0() const { return B0 * std::sin(theta); }
    double flux() const { return rho0 * v0; }
    double eta(double rho, double B2) const { return B2 / (rho * gamma_AD * C * std::pow(rho, exponent)); }
    /// vx on the supersonic branch for a given By (NaN if no real root: the flow would pass the sonic point).
    double vx(double By) const {
        const double F = flux(), b = F * v0 + cs * cs * rho0 + 0.5 * By0() * By0() - 0.5 * By * By;
        const double d = b * b - 4 * F * F * cs * cs;
        if (d < 0 || b <= 0)
            return std::numeric_limits<double>::quiet_NaN();
        return (b + std::sqrt(d)) / (2 * F);
    }
    double vy(double By) const { return Bx() * (By - By0()) / flux(); }
    double rho(double By) const { return flux() / vx(By); }
    /// The numerator vx By - vy Bx - v0 By0 (zero at both fixed points).
    double numerator(double By) const { return vx(By) * By - vy(By) * Bx() - v0 * By0(); }
    double dBy_dx(double By) const { return numerator(By) / eta(rho(By), Bx() * Bx() + By * By); }
    /// The downstream By: the zero of the numerator above By0 (bisection).
    double By_downstream() const {
        // vx stays real while Pi - By^2/2 >= 2 F c (the sonic point): By <= By_sonic
        const double F = flux(), Pi = F * v0 + cs * cs * rho0 + 0.5 * By0() * By0();
        const double By_sonic = std::sqrt(2 * (Pi - 2 * F * cs));
        double lo = By0() * (1 + 1e-9) + 1e-12, hi = By_sonic * (1 - 1e-12);
        if (!(numerator(hi) < 0))
            throw std::invalid_argument(
                "setup::CShock: the flow reaches the sonic point before the downstream "
                "state: no C-type solution (a J-type subshock would be needed)");
        for (int i = 0; i < 200; ++i) {
            const double mid = 0.5 * (lo + hi);
            (numerator(mid) > 0 ? lo : hi) = mid;
        }
        return 0.5 * (lo + hi);
    }
};

/// The RK4-integrated profile By(x), tabulated on a uniform grid and shifted so that By is halfway between
/// its upstream and downstream values at x = 0; outside the table the upstream / downstream state.
class CShockProfile {
  public:
    explicit CShockProfile(const CShock& s, double dx = 1e-3) : s_(s), dx_(dx) {
        if (!(s.v0 > s.B0 / std::sqrt(s.rho0)))
            throw std::invalid_argument("setup::CShockProfile: the inflow must be super-Alfvenic (v0 > v_A)");
        By2_ = s.By_downstream();
        double By = s.By0() + 1e-8 * (By2_ - s.By0());
        std::vector<double> t{By};
        auto f = [&](double b) { return s.dBy_dx(b); };
        const double stop = By2_ - 1e-9 * (By2_ - s.By0());
        for (int i = 0; i < 10000000 && By < stop; ++i) {
            const double k1 = f(By), k2 = f(By + 0.5 * dx * k1), k3 = f(By + 0.5 * dx * k2),
                         k4 = f(By + dx * k3);
            By += dx / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
            if (std::isnan(By))
                throw std::runtime_error("setup::CShockProfile: the integration failed");
            t.push_back(std::min(By, By2_));
        }
        table_ = std::move(t);
        const double half = 0.5 * (s.By0() + By2_);
        const auto it = std::lower_bound(table_.begin(), table_.end(), half);
        const std::size_t i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(1, it - table_.begin()));
        const double frac = (half - table_[i - 1]) / (table_[i] - table_[i - 1]);
        x0_ = (double(i - 1) + frac) * dx_;  // table coordinate of the midpoint
    }
    double By(double x) const {
        const double u = (x + x0_) / dx_;
        if (!(u > 0))
            return s_.By0();
        if (u >= double(table_.size() - 1))
            return By2_;
        const std::size_t i = static_cast<std::size_t>(u);
        const double f = u - double(i);
        return (1 - f) * table_[i] + f * table_[i + 1];
    }
    double vx(double x) const { return s_.vx(By(x)); }
    double vy(double x) const { return s_.vy(By(x)); }
    double rho(double x) const { return s_.rho(By(x)); }
    double By_downstream() const { return By2_; }
    double x_start() const { return -x0_; }                                 ///< where the table begins
    double x_end() const { return double(table_.size() - 1) * dx_ - x0_; }  ///< where it reaches downstream
    /// x where By crosses the given value (linear interpolation in the table).
    double x_at(double By_value) const {
        const auto it = std::lower_bound(table_.begin(), table_.end(), By_value);
        if (it == table_.begin())
            return x_start();
        if (it == table_.end())
            return x_end();
        const std::size_t i = static_cast<std::size_t>(it - table_.begin());
        return (double(i - 1) + (By_value - table_[i - 1]) / (table_[i] - table_[i - 1])) * dx_ - x0_;
    }
    const CShock& shock() const noexcept { return s_; }

  private:
    CShock s_;
    double dx_, By2_ = 0, x0_ = 0;
    std::vector<double> table_;
};

/// How the standing shock starts: on the semi-analytic profile, or as the discontinuous jump between the
/// upstream and downstream fixed points at x = 0 (both carry the same fluxes, so the jump is steady in the mean
/// and relaxes into the C-shock by ambipolar diffusion).
enum class CShockStart { profile, jump };

/// Standing-shock set-up in the shock frame: equal-mass particles (spacing dx0 = 1/nx upstream) placed by the
/// mass coordinate of the exact profile (or of the jump) on [-upstream, downstream], fluid state from the same,
/// and beyond each end a block of fixed particles in the upstream (resp. downstream) state moving with its
/// velocity: an inflow piston at v0 and an outflow piston at vx2.  The upstream region shrinks at v0, so it must
/// be longer than v0 t_end plus the precursor.  Isothermal EOS (phys.eos.cs is set to s.cs).
template <class Phys>
System<Phys> c_shock(Phys phys, const CShockProfile& prof, int nx, double upstream, double downstream,
                     CShockStart start = CShockStart::profile) {
    static_assert(Phys::dim == 1 && Phys::vdim == 3 && Phys::magnetic,
                  "setup::c_shock: 1D MHD with three components");
    using Real = typename Phys::real_type;
    using K = typename Phys::kernel_type;
    const CShock& s = prof.shock();
    if (nx < 2)
        throw std::invalid_argument("setup::c_shock: nx = " + std::to_string(nx) + " must be >= 2");
    if (!(upstream > 0 && downstream > 0))
        throw std::invalid_argument("setup::c_shock: the region lengths must be > 0");
    phys.eos.cs = s.cs;
    const double dx0 = 1.0 / nx, m = s.rho0 * dx0;
    const double rho2 = s.rho(prof.By_downstream());
    const bool jump = start == CShockStart::jump;
    auto By_at = [&](double x) { return jump ? (x < 0 ? s.By0() : prof.By_downstream()) : prof.By(x); };
    typename System<Phys>::particles_type ps;
    std::vector<double> xs;
    std::vector<std::uint8_t> fixed;
    // boundary depth: 2 kernel radii of the local smoothing length
    const int layers_up = static_cast<int>(std::ceil(2.0 * K::support * phys.hfact)) + 1;
    const int layers_down = layers_up;
    for (int i = layers_up; i >= 1; --i) {
        xs.push_back(-upstream - (i - 0.5) * dx0);
        fixed.push_back(1);
    }
    // fluid: integrate the mass coordinate with a fine step, dropping a particle every m
    {
        const double step = std::min(1e-3, 0.01 * dx0 * s.rho0 / rho2);
        double x = -upstream, M = 0.5 * m, acc = 0;
        while (x < downstream) {
            const double r = 0.5 * (s.rho(By_at(x)) + s.rho(By_at(x + step)));
            if (acc + r * step >= M) {  // the particle lies inside this sub-step
                const double xi = x + (M - acc) / r;
                if (xi >= downstream)
                    break;
                xs.push_back(xi);
                fixed.push_back(0);
                M += m;
                continue;
            }
            acc += r * step;
            x += step;
        }
    }
    const double dx2 = m / rho2, x_last = xs.back();
    for (int i = 1; i <= layers_down; ++i) {
        xs.push_back(x_last + i * dx2);
        fixed.push_back(1);
    }
    const index_t n = static_cast<index_t>(xs.size());
    ps.resize(n);
    for (index_t a = 0; a < n; ++a) {
        const double x = xs[static_cast<std::size_t>(a)];
        const double By =
            fixed[static_cast<std::size_t>(a)] ? (x < 0 ? s.By0() : prof.By_downstream()) : By_at(x);
        const double rho = s.rho(By);
        ps.x(a, 0) = Real(x);
        ps.m[a] = Real(m);
        ps.rho[a] = Real(rho);
        ps.h[a] = Real(phys.hfact * m / rho);
        ps.u[a] = 0;
        ps.fixed[static_cast<std::size_t>(a)] = fixed[static_cast<std::size_t>(a)];
        ps.v(a, 0) = Real(s.vx(By));
        ps.v(a, 1) = Real(s.vy(By));
        ps.B(a, 0) = Real(s.Bx());
        ps.B(a, 1) = Real(By);
    }
    Box<1, Real> box;
    box.lo[0] = Real(xs.front() - dx0);
    box.hi[0] = Real(xs.back() + dx2);
    box.periodic[0] = false;
    return System<Phys>(std::move(phys), box, std::move(ps));
}

}  // namespace spmhd::setup
