// SPDX-License-Identifier: MIT
// System<Physics>: particles + box + neighbour search + time; computes rates, kicks and drifts.
#pragma once

#include "spmhd/core/box.hpp"
#include "spmhd/core/errors.hpp"
#include "spmhd/core/particles.hpp"
#include "spmhd/core/permutation.hpp"
#include "spmhd/core/step_scratch.hpp"
#include "spmhd/core/validate.hpp"
#include "spmhd/divb/policies.hpp"
#include "spmhd/kernel/evaluate.hpp"
#include "spmhd/hydro/density.hpp"
#include "spmhd/hydro/forces.hpp"
#include "spmhd/neighbours/cell_grid.hpp"
#include "spmhd/neighbours/neighbour_list.hpp"
#include "spmhd/neighbours/tree.hpp"
#include "spmhd/nonideal/terms.hpp"
#include "spmhd/physics/phase_times.hpp"

#include <algorithm>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <utility>
#include <cstdint>
#include <vector>

namespace spmhd {

/// A particle system evolved by a Physics composition (e.g. Hydro<...>).  The stepper drives it through
///   compute_rates()  density, h and Omega, EOS, then the force loop, then the timestep;
///   kick(dt)         v += dt a, u += dt du        (free particles only);
///   drift(dt)        x += dt v, wrapped into periodic directions (boundary particles included), h predicted;
///   end_step(dt)     switch updates, t += dt;
///   kick_drift_predict, close_step: a kick-drift-kick leapfrog's kicks, drift and end_step in two passes.
/// Boundary particles (`fixed`) keep their initial v, u and B; their h, rho and Omega are solved once at set-up with the
/// same summation as their free neighbours and then frozen; they move rigidly with their velocity and act only as
/// neighbours (e.g. the inflow ends of a shock tube).
template <class Phys>
class System {
public:
    using physics_type = Phys;
    using real_type = typename Phys::real_type;
    static constexpr int dim = Phys::dim;
    static constexpr int vdim = Phys::vdim;
    using particles_type = ParticleData<dim, vdim, real_type>;
    using box_type = Box<dim, real_type>;

    /// Validates parameters and particles (core/validate.hpp: throws InputError naming the particle and value),
    /// initialises the switches and computes the first rates.  A PhysicsError while doing so (an h iteration
    /// that fails, a kernel wider than half the periodic box) means that the initial state cannot be evolved:
    /// it is rethrown as an InputError with the same message.
    System(Phys physics, box_type box, particles_type particles) try
        : phys_(std::move(physics)), box_(box), ps_(std::move(particles)) {
        wrapped_ = validate::system_input(phys_, box_, ps_);  // hook: the checks live in core/validate.hpp
        if constexpr (!Phys::nonideal) ps_.release_nonideal_fields();  // never read without non-ideal terms
        if constexpr (!Phys::euler_potentials) ps_.release_euler_potentials();  // nor these without Euler potentials
        // boundary particles: h, rho and Omega from the same summation as their free neighbours, once, then frozen
        if (std::any_of(ps_.fixed.begin(), ps_.fixed.end(), [](std::uint8_t f) { return f != 0; })) {
            const auto B0 = ps_.B;
            compute_density(true);
            ps_.B = B0;
        }
        if constexpr (Phys::euler_potentials) {
            compute_density();  // B from the potentials
        } else if constexpr (Phys::magnetic) {  // the set-up gives B; the evolved variable is B/rho with the SPH density
            const auto B0 = ps_.B;
            compute_density();
            for (index_t a = 0; a < ps_.size(); ++a) ps_.Bevol.row(a) = B0.row(a) / ps_.rho[a];
        }
        for_each_term([&](const auto& t) { if constexpr (requires { t.initialise(ps_); }) t.initialise(ps_); });
        compute_rates();
        for_each_term([&](const auto& t) { if constexpr (requires { t.initialise(ps_); }) t.initialise(ps_); });
    } catch (const PhysicsError& e) {
        throw InputError(std::string("spmhd::System: the initial state cannot be evolved: ") + e.what());
    }

    particles_type& particles() noexcept { return ps_; }
    const particles_type& particles() const noexcept { return ps_; }
    const box_type& box() const noexcept { return box_; }
    Phys& physics() noexcept { return phys_; }
    const Phys& physics() const noexcept { return phys_; }
    /// The symmetric list of the last density pass (a view of assembler_'s gather list and the extra pairs).
    neighbours::SymmetricList neighbour_list() const noexcept { return {&assembler_, &extra_}; }

    real_type time() const noexcept { return t_; }
    void set_time(real_type t) noexcept { t_ = t; }
    long steps() const noexcept { return steps_; }
    /// Largest stable step from the last compute_rates(): min_a min(C_cour h_a / v_sig,a, C_force sqrt(h_a/|a_a|)).
    real_type timestep() const noexcept { return dt_; }
    const hydro::DensityStats& density_stats() const noexcept { return dstats_; }
    const hydro::ForceStats& force_stats() const noexcept { return fstats_; }
    /// Wall-clock time per phase since construction or the last reset_phase_times().
    const PhaseTimes& phase_times() const noexcept { return times_; }
    void reset_phase_times() noexcept { times_ = PhaseTimes{}; }

    /// Density (h-rho iteration) and equation of state; B = rho (B/rho) in MHD.  After a drift, d(div v)/dt is the
    /// change of div v since the last pass over the time drifted; a pass that throws (h that does not converge) leaves
    /// it zero, not a half-made rate, so that a retry's drift predicts h to first order.
    void compute_density(bool solve_fixed = false) {
        using K = typename Phys::kernel_type;
        const index_t n = ps_.size();
        {
            detail::PhaseTimer timer(times_.neighbours);
            // refreshed, not built, for up to tree_build_every_ - 1 passes while the particles have moved little
            const real_type limit = real_type(0.1) * real_type(K::support) * (n > 0 ? ps_.h.minCoeff() : real_type(0));
            if (tree_refreshes_ + 1 < tree_build_every_ && tree_.refresh(ps_.x, limit)) {
                ++tree_refreshes_;
            } else {
                tree_.build(box_, ps_.x);
                tree_refreshes_ = 0;
            }
        }
        const bool moved = drifted_ > 0;  // since the last pass: then d(div v)/dt is the difference over drifted_
        {
            detail::PhaseTimer timer(times_.density);
            if (moved) ps_.ddivv_dt = ps_.divv;  // the last pass's div v, for the difference below
            try {
                dstats_ = hydro::compute_density<K>(box_, ps_, tree_, real_type(phys_.hfact),
                                                    real_type(phys_.h_tolerance), phys_.max_h_iterations, solve_fixed,
                                                    nullptr, &assembler_, tree_build_every_ > 1 ? &kept_runs_ : nullptr);
            } catch (...) {
                if (moved) ps_.ddivv_dt.setZero();  // it holds the last pass's div v, not a rate
                drifted_ = 0;
                throw;
            }
        }
        detail::PhaseTimer timer(times_.update);
        if (solve_fixed)
            for (index_t a = 0; a < n; ++a)
                if (ps_.is_fixed(a)) ps_.divv[a] = 0, ps_.shear2[a] = 0;
        if (moved) {
            ps_.ddivv_dt = (ps_.divv - ps_.ddivv_dt) / drifted_;
            drifted_ = 0;
        }
        index_t bad = n;  // the first particle with a negative or NaN u (min over threads: the same for any count)
#pragma omp parallel for schedule(static) reduction(min : bad)
        for (index_t a = 0; a < n; ++a) {
            if (Phys::eos_type::evolves_energy && !(ps_.u[a] >= 0)) {  // e.g. after the predictor half kick
                bad = std::min(bad, a);
                continue;
            }
            const auto th = phys_.eos.evaluate(ps_.rho[a], ps_.u[a]);
            ps_.P[a] = th.P;
            ps_.cs[a] = th.cs;
        }
        if (bad < n)
            throw PhysicsError(detail::cat("spmhd::System: particle ", bad, " has internal energy u = ", ps_.u[bad],
                                           " at t = ", t_, " (negative or NaN) before the equation of state; "
                                           "reduce the timestep or add dissipation"));
        if constexpr (Phys::euler_potentials) {
            euler_field();
        } else if constexpr (Phys::magnetic) {
            field_from_Bevol();
        }
        if constexpr (Phys::magnetic) cleaning_speeds();
    }

    /// Cleaning speed: c_h,a = overclean x fast speed sqrt(c_s^2 + v_A^2) (variable speed), or its maximum over
    /// the particles (constant-speed schemes; Tricco & Price 2012).
    void cleaning_speeds() {
        constexpr divb::Kind k = Phys::divb_kind;
        if constexpr (k == divb::Kind::dedner || k == divb::Kind::constrained || k == divb::Kind::constrained_varspeed) {
            const index_t n = ps_.size();
            real_type cmax = 0;
#pragma omp parallel for schedule(static) reduction(max : cmax)
            for (index_t a = 0; a < n; ++a) {
                real_type over = 1;
                if constexpr (requires { phys_.divb().overclean; }) over = real_type(phys_.divb().overclean);
                ps_.ch[a] = over * std::sqrt(ps_.cs[a] * ps_.cs[a] + ps_.B.row(a).matrix().squaredNorm() / ps_.rho[a]);
                cmax = std::max(cmax, ps_.ch[a]);
            }
            if constexpr (k != divb::Kind::constrained_varspeed) ps_.ch.setConstant(cmax);
        }
    }

    /// Energy in the cleaning field: sum m psi^2/(2 rho c_h^2) (Tricco & Price 2012, eq. 11), psi/c_h evolved or not.
    real_type cleaning_energy() const {
        constexpr divb::Kind k = Phys::divb_kind;
        real_type e = 0;
        if constexpr (k == divb::Kind::dedner || k == divb::Kind::constrained || k == divb::Kind::constrained_varspeed) {
            for (index_t a = 0; a < ps_.size(); ++a) {
                if (ps_.is_fixed(a)) continue;
                const real_type psi_over_c = k == divb::Kind::constrained_varspeed ? ps_.psi[a] : ps_.psi[a] / ps_.ch[a];
                e += real_type(0.5) * ps_.m[a] * psi_over_c * psi_over_c / ps_.rho[a];
            }
        }
        return e;
    }

    /// Density and equation of state (compute_density), then the symmetric neighbour list at the current positions:
    /// the density pass's gather list plus the few pairs that only the neighbour's kernel reaches (no second query).
    void compute_density_and_neighbours() {
        compute_density();
        detail::PhaseTimer timer(times_.neighbours);
        // the pairs wait in the step's scratch, idle between the density pass and the force loop, as far as it holds
        // them (it does, from the first force loop on: the records take 16-24 numbers per particle)
        const std::size_t room = detail::step_scratch_room<neighbours::ExtraPair>();
        neighbours::extra_pairs(assembler_, box_, ps_.x, ps_.h, real_type(Phys::kernel_type::support), extra_,
                                list_workspace_, {detail::step_scratch<neighbours::ExtraPair>(room), room});
    }

    /// Density, equation of state, forces (and induction), timestep.  With nonideal::SuperTimestepping the force
    /// loop, ps.D, ps.eta and timestep() hold only the Hall term; parabolic_timestep() gives the Ohmic + ambipolar
    /// limit, and compute_diffusion_rates() their rates.
    void compute_rates() {
        const index_t n = ps_.size();
        compute_density_and_neighbours();
        if constexpr (Phys::nonideal) {
            detail::PhaseTimer timer(times_.force);
            current_density<Phys::force_loop_part>(ps_.J, ps_.D, ps_.eta);
        }
        if constexpr (Phys::super_timestepping) {  // the parabolic coefficients alone (no J needed) for their limit
            eta_diff_.resize(n);
            for (index_t a = 0; a < n; ++a) eta_diff_[a] = eta_sum<nonideal::Part::parabolic>(local_state(a));
            dt_parabolic_ = nonideal_limit(eta_diff_);
        }
        {
            detail::PhaseTimer timer(times_.force);
            fstats_ = hydro::compute_forces(phys_, box_, ps_, neighbour_list(), tree_.order());  // along the Morton curve
        }
        detail::PhaseTimer timer(times_.update);
        // min is exact, so the reduction gives the same dt for any number of threads; `bad` the first bad particle
        real_type dt = std::numeric_limits<real_type>::infinity();
        index_t bad = n;
#pragma omp parallel for schedule(static) reduction(min : dt, bad)
        for (index_t a = 0; a < n; ++a) {
            if (ps_.is_fixed(a)) continue;
            const real_type acc = ps_.a.row(a).matrix().norm();
            if (!std::isfinite(acc) || !std::isfinite(ps_.du[a]) || !ps_.dBevol.row(a).allFinite() ||
                !std::isfinite(ps_.dpsi[a]) || !std::isfinite(ps_.vsig[a])) {
                bad = std::min(bad, a);
                continue;
            }
            const real_type dtc = real_type(phys_.courant) * ps_.h[a] / ps_.vsig[a];
            const real_type dtf = acc > 0 ? real_type(phys_.force_factor) * std::sqrt(ps_.h[a] / acc)
                                          : std::numeric_limits<real_type>::infinity();
            dt = std::min({dt, dtc, dtf});
        }
        if (bad < n)
            throw PhysicsError(detail::cat("spmhd::System: particle ", bad, " has a non-finite rate (|a| = ",
                                           ps_.a.row(bad).matrix().norm(), ", du/dt = ", ps_.du[bad], ", dpsi/dt = ",
                                           ps_.dpsi[bad], ", v_sig = ", ps_.vsig[bad], ") at t = ", t_));
        dt_ = dt;
        // explicit non-ideal limit dt < C h^2 / eta (Wurster, Price & Ayliffe 2014); Hall only with super-timestepping
        if constexpr (Phys::nonideal) dt_ = std::min(dt_, nonideal_limit(ps_.eta));
        if (!(dt_ > 0)) throw PhysicsError(detail::cat("spmhd::System: the timestep collapsed to ", dt_, " at t = ", t_));
    }

    /// Super-timestepping: min_a C_nimhd h_a^2 / eta_a over the parabolic terms (Ohmic + ambipolar) at the last
    /// compute_rates() (infinity where they vanish); timestep() leaves this limit out.
    real_type parabolic_timestep() const noexcept { return dt_parabolic_; }

    /// Super-timestepping sub-step: the rates of the parabolic non-ideal terms alone at the current B/rho and u,
    ///   J_a from B = rho (B/rho), D_a = sum over Ohmic and ambipolar terms,
    ///   d(B_a/rho_a)/dt = -sum_b m_b [ f_a (rhat x D_a) + f_b (rhat x D_b) ],  du_a/dt = D_a.J_a/rho_a,
    /// the same pair formulas as the force loop.  Positions, rho, h, Omega and the neighbour list are those of the
    /// last compute_rates() or compute_density_and_neighbours(): the density is NOT recomputed here, so over the
    /// sub-steps of a super-step rho is held fixed and B = rho (B/rho) changes only through B/rho.  Writes ps.B and
    /// the two rate arrays (zero for boundary particles; du zero without an energy equation), leaves ps.J, ps.D,
    /// ps.dBevol and ps.du alone, and returns the explicit limit min_a C_nimhd h_a^2/eta_a of this state.
    real_type compute_diffusion_rates(typename particles_type::template Vectors<vdim>& dBevol,
                                      typename particles_type::Scalars& du) {
        static_assert(Phys::super_timestepping, "spmhd::System::compute_diffusion_rates needs nonideal::SuperTimestepping");
        using K = typename Phys::kernel_type;
        constexpr real_type R = real_type(K::support);
        constexpr bool evolve_u = Phys::eos_type::evolves_energy;
        const index_t n = ps_.size();
        field_from_Bevol();
        current_density<nonideal::Part::parabolic>(J_diff_, D_diff_, eta_diff_);
        dBevol.resize(n, vdim);
        du.resize(n);
#pragma omp parallel for schedule(dynamic, 64)
        for (index_t a = 0; a < n; ++a) {
            Vec<3, real_type> dB = Vec<3, real_type>::Zero();
            const Vec<3, real_type> Da = D_diff_.row(a).transpose().matrix();
            if (!ps_.is_fixed(a)) {
                const Vec<dim, real_type> xa = ps_.pos(a);
                const real_type fa0 = real_type(1) / (ps_.omega[a] * ps_.rho[a] * ps_.rho[a]);
                neighbour_list().for_each(a, [&](index_t b) {
                    Vec<dim, real_type> d = xa - ps_.pos(b);
                    box_.minimum_image(d);
                    const real_type r = d.norm();
                    if (!(r < R * ps_.h[a] || r < R * ps_.h[b]) || !(r > 0)) return;
                    const real_type fa = kernel::dw_dr<K, dim>(r, ps_.h[a]) * fa0;
                    const real_type fb = kernel::dw_dr<K, dim>(r, ps_.h[b]) / (ps_.omega[b] * ps_.rho[b] * ps_.rho[b]);
                    dB += nonideal::induction_pair<dim>(Vec<dim, real_type>(d / r), ps_.m[b], fa, fb, Da,
                                                        Vec<3, real_type>(D_diff_.row(b).transpose().matrix()));
                });
            }
            dBevol.row(a) = dB.transpose().array();
            du[a] = evolve_u && !ps_.is_fixed(a)
                        ? nonideal::heating(Da, Vec<3, real_type>(J_diff_.row(a).transpose().matrix()), ps_.rho[a])
                        : real_type(0);
        }
        return nonideal_limit(eta_diff_);
    }

    void kick(real_type dt) {
        detail::PhaseTimer timer(times_.update);
        const index_t n = ps_.size();
        constexpr bool evolve_u = Phys::eos_type::evolves_energy;
#pragma omp parallel for schedule(static)
        for (index_t a = 0; a < n; ++a) {
            if (ps_.is_fixed(a)) continue;
            ps_.v.row(a) += dt * ps_.a.row(a);
            if constexpr (evolve_u) ps_.u[a] += dt * ps_.du[a];
            if constexpr (Phys::magnetic && !Phys::euler_potentials) ps_.Bevol.row(a) += dt * ps_.dBevol.row(a);
            if constexpr (Phys::magnetic) ps_.psi[a] += dt * ps_.dpsi[a];
        }
    }

    void drift(real_type dt) {
        detail::PhaseTimer timer(times_.update);
        const index_t n = ps_.size();
#pragma omp parallel for schedule(static)
        for (index_t a = 0; a < n; ++a) {  // boundary particles too: they move rigidly with their fixed velocity
            for (int k = 0; k < dim; ++k) ps_.x(a, k) = box_.wrap(k, ps_.x(a, k) + dt * ps_.v(a, k));
            if (!ps_.is_fixed(a)) ps_.h[a] *= predicted_h_factor(a, dt);
        }
        drifted_ += dt;
    }

    /// The first half of a kick-drift-kick step (time/leapfrog.hpp) in one pass over blocks of particles, each array
    /// read and written once: the arithmetic of kick(kick_dt), saving v, u, B/rho and psi, drift(drift_dt) and
    /// kick(predict_dt) in turn, and the same bits,
    ///   v^{1/2} = v + kick_dt a (no kick where kick_dt = 0), saved in `half` (and u, B/rho, psi likewise);
    ///   x += drift_dt v^{1/2} (wrapped), h predicted as drift() does;  v* = v^{1/2} + predict_dt a (and u*, B*, psi*).
    /// `half` has Eigen members v, u, Bevol and psi (the last two written in MHD only).
    template <class Half>
    void kick_drift_predict(real_type kick_dt, real_type drift_dt, real_type predict_dt, Half& half) {
        detail::PhaseTimer timer(times_.update);
        constexpr bool evolve_u = Phys::eos_type::evolves_energy;
        constexpr bool evolve_B = Phys::magnetic && !Phys::euler_potentials;
        const index_t n = ps_.size();
        const bool open = kick_dt != 0;
        half.v.resize(n, vdim);
        half.u.resize(n);
        if constexpr (Phys::magnetic) { half.Bevol.resize(n, vdim); half.psi.resize(n); }
        // In blocks of up to 32768 particles (update_block), field by field: each loop streams 3-5 columns, not the
        // ~36 of one loop over every field.  The columns are large allocations, each usually its own mmap and so at
        // the same offset in its page as the others; one loop over all of them made the update phase ~3 times as
        // long at 64^3 (scripts/ab-step.sh, every column from mmap: 0.35 with the blocks, and 1.00-1.03 with every
        // column from the heap).  The same arithmetic for each particle: the same bits.
        const index_t block = update_block(n);
#pragma omp parallel for schedule(static)
        for (index_t a0 = 0; a0 < n; a0 += block) {
            const index_t a1 = std::min(n, a0 + block);
            for (int k = 0; k < vdim; ++k)
                for (index_t a = a0; a < a1; ++a) {
                    const bool free = !ps_.is_fixed(a);
                    const bool kick = open && free;
                    const real_type v = kick ? ps_.v(a, k) + kick_dt * ps_.a(a, k) : ps_.v(a, k);
                    half.v(a, k) = v;
                    if (free) ps_.v(a, k) = v + predict_dt * ps_.a(a, k);
                    if (k < dim) ps_.x(a, k) = box_.wrap(k, ps_.x(a, k) + drift_dt * v);  // (v^{1/2})
                }
            for (index_t a = a0; a < a1; ++a) {
                const bool free = !ps_.is_fixed(a);
                const bool kick = open && free;
                const real_type u = kick && evolve_u ? ps_.u[a] + kick_dt * ps_.du[a] : ps_.u[a];
                half.u[a] = u;
                if (free && evolve_u) ps_.u[a] = u + predict_dt * ps_.du[a];
            }
            if constexpr (Phys::magnetic) {
                for (int k = 0; k < vdim; ++k)
                    for (index_t a = a0; a < a1; ++a) {
                        const bool free = !ps_.is_fixed(a);
                        const bool kick = open && free;
                        const real_type B =
                            kick && evolve_B ? ps_.Bevol(a, k) + kick_dt * ps_.dBevol(a, k) : ps_.Bevol(a, k);
                        half.Bevol(a, k) = B;
                        if (free && evolve_B) ps_.Bevol(a, k) = B + predict_dt * ps_.dBevol(a, k);
                    }
                for (index_t a = a0; a < a1; ++a) {
                    const bool free = !ps_.is_fixed(a);
                    const bool kick = open && free;
                    const real_type psi = kick ? ps_.psi[a] + kick_dt * ps_.dpsi[a] : ps_.psi[a];
                    half.psi[a] = psi;
                    if (free) ps_.psi[a] = psi + predict_dt * ps_.dpsi[a];
                }
            }
            for (index_t a = a0; a < a1; ++a)
                if (!ps_.is_fixed(a)) ps_.h[a] *= predicted_h_factor(a, drift_dt);
        }
        drifted_ += drift_dt;
    }

    /// The end of a kick-drift-kick step in one pass over blocks of particles: the closing kick from the saved
    /// half step
    ///   v^{n+1} = v^{1/2} + close_dt a (and u, B/rho, psi; free particles), B = rho (B/rho), and the check of
    /// end_step(dt), then its switch updates and t += dt (the same bits as the closing kick and end_step(dt)).
    template <class Half>
    void close_step(real_type close_dt, const Half& half, real_type dt) {
        detail::PhaseTimer timer(times_.update);
        constexpr bool evolve_u = Phys::eos_type::evolves_energy;
        constexpr bool evolve_B = Phys::magnetic && !Phys::euler_potentials;
        const index_t n = ps_.size();
        index_t bad = n;  // the first bad particle, for any number of threads
        // in blocks, field by field, as kick_drift_predict
        const index_t block = update_block(n);
#pragma omp parallel for schedule(static) reduction(min : bad)
        for (index_t a0 = 0; a0 < n; a0 += block) {
            const index_t a1 = std::min(n, a0 + block);
            for (int k = 0; k < vdim; ++k)
                for (index_t a = a0; a < a1; ++a)
                    if (!ps_.is_fixed(a)) ps_.v(a, k) = half.v(a, k) + close_dt * ps_.a(a, k);
            if constexpr (evolve_u)
                for (index_t a = a0; a < a1; ++a)
                    if (!ps_.is_fixed(a)) ps_.u[a] = half.u[a] + close_dt * ps_.du[a];
            if constexpr (Phys::magnetic) {
                if constexpr (evolve_B)
                    for (int k = 0; k < vdim; ++k)
                        for (index_t a = a0; a < a1; ++a)
                            if (!ps_.is_fixed(a)) ps_.Bevol(a, k) = half.Bevol(a, k) + close_dt * ps_.dBevol(a, k);
                for (index_t a = a0; a < a1; ++a)
                    if (!ps_.is_fixed(a)) ps_.psi[a] = half.psi[a] + close_dt * ps_.dpsi[a];
            }
            if constexpr (evolve_B)  // corrected, not predicted, B/rho (as field_from_Bevol)
                for (int k = 0; k < vdim; ++k)
                    for (index_t a = a0; a < a1; ++a) ps_.B(a, k) = ps_.rho[a] * ps_.Bevol(a, k);
            for (index_t a = a0; a < a1; ++a)
                if (bad_state(a)) bad = std::min(bad, a);
        }
        for_each_term([&](const auto& t) { if constexpr (requires { t.update(ps_, dt); }) t.update(ps_, dt); });
        report_bad_state(bad);
        t_ += dt;
        ++steps_;
        reorder_if_due();
    }

    /// After a step: switch updates, a check of the evolved state, t += dt (and the reordering, when due).
    void end_step(real_type dt) {
        detail::PhaseTimer timer(times_.update);
        if constexpr (Phys::magnetic && !Phys::euler_potentials) field_from_Bevol();  // corrected, not predicted, B/rho
        for_each_term([&](const auto& t) { if constexpr (requires { t.update(ps_, dt); }) t.update(ps_, dt); });
        check_state();
        t_ += dt;
        ++steps_;
        reorder_if_due();
    }

    /// Build the density pass's tree at least every `passes` density passes (1: at every pass).  Between builds the
    /// tree is refreshed (neighbours::Tree::refresh: the positions in its slot order, and a bound on how far the
    /// particles have moved since, which its walks add to their radius), and each cluster's walk is kept while it
    /// still holds every candidate (hydro::KeptClusterRuns); a build comes early once the particles may have moved
    /// more than 0.1 R h_min.  The density pass finds the same neighbours either way (in the order of the tree's
    /// slots, which a build changes a little, so sums differ by round-off).  Default 4: the step 0.96-0.98 of that with
    /// a build at every pass (scripts/ab-step.sh at 64^3).
    void set_tree_rebuild_interval(int passes) {
        if (passes < 1)
            throw std::invalid_argument(detail::cat("spmhd::System::set_tree_rebuild_interval: the interval ", passes,
                                                    " is below 1 (1: build at every density pass)"));
        tree_build_every_ = passes;
    }
    int tree_rebuild_interval() const noexcept { return tree_build_every_; }
    /// The walks' skin of hydro::KeptClusterRuns: a cluster's leaves are walked (1 + skin) times further than it
    /// needs, so that they serve while its particles move by up to skin/2 of that (default 0.15).
    void set_tree_skin(real_type skin) {
        if (!(skin >= 0) || !std::isfinite(skin))
            throw std::invalid_argument(detail::cat("spmhd::System::set_tree_skin: the skin ", skin,
                                                    " is negative or not finite"));
        kept_runs_.skin = skin;
    }

    /// Reorder the particles in memory every `steps` steps (0, the default: never), after the step's end
    /// (close_step, end_step): reorder_particles().  As the flow moves particles away from the Morton order they had,
    /// neighbours drift apart in memory and every pass over them slows (on the benchmark's flow at 64^3 the step took
    /// some 15% longer after 20 steps); each reordering restores it.  Particle indices then change at those steps:
    /// original_index() gives each particle's index at construction.
    void set_reorder_interval(int steps) {
        if (steps < 0)
            throw std::invalid_argument(detail::cat("spmhd::System::set_reorder_interval: the interval ", steps,
                                                    " is negative (0: never reorder)"));
        reorder_every_ = steps;
    }
    int reorder_interval() const noexcept { return reorder_every_; }

    /// Permute the particles into the Morton order of the last density pass's tree (ParticleData::permute: particle j
    /// becomes the one in slot j), with the tree and the neighbour list renamed to match, so that the next step goes on
    /// from exactly the state that was (the same neighbours, in the same order within the gather list; only the few
    /// extra pairs, renamed into increasing new index, are then summed in another order: round-off).  Between steps
    /// only (a stepper holds no per-particle state then).
    void reorder_particles() {
        using neighbours::list_index_t;
        const auto n = static_cast<std::size_t>(ps_.size());
        const index_t* order = tree_.order();  // (read until relabel_in_order, last)
        // Each array below lies in the step's scratch, idle between steps, so that reordering needs no memory beyond
        // the step's own: first the permutation's column,
        ps_.permute(order, detail::step_scratch<real_type>(n));
        {  // then the original indices' new order (in the lists' own index type: fits, the lists' own check),
            list_index_t* const renamed = detail::step_scratch<list_index_t>(n);
#pragma omp parallel for schedule(static)
            for (std::size_t j = 0; j < n; ++j)
                renamed[j] = static_cast<list_index_t>(
                    original_.empty() ? order[j] : index_t(original_[static_cast<std::size_t>(order[j])]));
            original_.assign(renamed, renamed + n);
        }
        // then the inverse permutation and room for the extra pairs
        const auto arrays = detail::step_scratch<list_index_t, neighbours::ExtraPair>(n, extra_.pairs());
        list_index_t* const inverse = arrays.first;
#pragma omp parallel for schedule(static)
        for (std::size_t j = 0; j < n; ++j) inverse[static_cast<std::size_t>(order[j])] = static_cast<list_index_t>(j);
        assembler_.relabel(order, inverse);
        // the extra pairs renamed, each row in increasing new index: what extra_pairs() would find again, bitwise
        neighbours::relabel_extra_pairs(extra_, inverse, {arrays.second, extra_.pairs()});
        tree_.relabel_in_order();
    }
    /// The index particle a had when the System was constructed (a, until the particles are first reordered).
    index_t original_index(index_t a) const noexcept {
        return original_.empty() ? a : index_t(original_[static_cast<std::size_t>(a)]);
    }
    /// Set every particle's original_index(), e.g. those of a checkpointed run that had reordered its particles
    /// (io::restore): original[a] for particle a, a permutation of 0 .. n-1.  Throws std::invalid_argument naming
    /// the first entry that is out of range or repeated, or a wrong length.
    void restore_original_indices(const std::vector<index_t>& original) {
        const std::size_t n = static_cast<std::size_t>(ps_.size());
        if (original.size() != n)
            throw std::invalid_argument(detail::cat("spmhd::System::restore_original_indices: ", original.size(),
                                                    " original indices for ", n, " particles"));
        if (const std::size_t a = first_not_in_permutation(original.data(), n, index_t(0)); a < n) {
            const index_t o = original[a];
            throw std::invalid_argument(detail::cat(
                "spmhd::System::restore_original_indices: the original index ", o, " of particle ", a,
                o < 0 || static_cast<std::size_t>(o) >= n ? detail::cat(" is outside 0 .. ", n - 1)
                                                          : std::string(" is given twice (not a permutation)")));
        }
        bool identity = true;
        for (std::size_t a = 0; a < n; ++a) identity = identity && original[a] == index_t(a);
        if (identity) {
            original_.clear();
            return;
        }
        original_.assign(original.size(), 0);
        for (std::size_t a = 0; a < n; ++a) original_[a] = static_cast<neighbours::list_index_t>(original[a]);
    }

    /// Throws PhysicsError naming the first particle with a negative or non-finite u, or non-finite x or v.
    void check_state() const {
        const index_t n = ps_.size();
        index_t bad = n;  // the first bad particle, for any number of threads
#pragma omp parallel for schedule(static) reduction(min : bad)
        for (index_t a = 0; a < n; ++a)
            if (bad_state(a)) bad = std::min(bad, a);
        report_bad_state(bad);
    }

private:
    /// Particles per block of the update passes (kick_drift_predict, close_step): n/16 (16 blocks, so that every
    /// thread takes several), within [1024, 32768] (at most 256 KB of each column).
    static index_t update_block(index_t n) noexcept { return std::clamp<index_t>(n / 16, 1024, 32768); }
    void reorder_if_due() {  // (timed with the step's end, in the update phase)
        if (reorder_every_ > 0 && steps_ % reorder_every_ == 0) reorder_particles();
    }
    /// The factor of h_a over a drift by dt: predicted for the next density pass from d ln h/dt = div v / d
    /// (continuity equation), integrated over the drift to second order with div v at the drift's midpoint,
    /// drifted_ + dt/2 after the last pass, from its rate between the last two passes; so that the h-rho iteration
    /// usually converges in one Newton step.  The factor is bounded; the pass finds the root whatever the guess.
    real_type predicted_h_factor(index_t a, real_type dt) const noexcept {
        const real_type divv_mid = ps_.divv[a] + (drifted_ + dt / 2) * ps_.ddivv_dt[a];
        return std::clamp(std::exp(dt * divv_mid / real_type(dim)), real_type(0.8), real_type(1.25));
    }
    /// A negative or NaN u (with an energy equation), or a non-finite x, v, B/rho or psi.
    bool bad_state(index_t a) const noexcept {
        return (Phys::eos_type::evolves_energy && !(ps_.u[a] >= 0)) || !ps_.x.row(a).allFinite() ||
               !ps_.v.row(a).allFinite() || !ps_.Bevol.row(a).allFinite() || !std::isfinite(ps_.psi[a]);
    }
    /// Throws PhysicsError naming particle `bad` (none where bad == size()).
    void report_bad_state(index_t bad) const {
        if (bad == ps_.size()) return;
        if (Phys::eos_type::evolves_energy && !(ps_.u[bad] >= 0))
            throw PhysicsError(detail::cat("spmhd::System: particle ", bad, " has internal energy u = ", ps_.u[bad],
                                           " at t = ", t_, " (negative or NaN); reduce the timestep or add dissipation"));
        throw PhysicsError(detail::cat("spmhd::System: particle ", bad, " has a non-finite position, velocity or magnetic field at t = ", t_));
    }

    /// B = rho (B/rho), the physical field from the evolved variable.
    void field_from_Bevol() {
        const index_t n = ps_.size();
#pragma omp parallel for schedule(static)
        for (index_t a = 0; a < n; ++a) ps_.B.row(a) = ps_.rho[a] * ps_.Bevol.row(a);
    }

    /// B = grad alpha_E x grad beta_E from SPH gradients over the density pass's gather list (2D: beta_E = z, so
    /// B = (d alpha/dy, -d alpha/dx, 0)); grad A_a = -1/(Omega_a rho_a) sum_b m_b (A_a - A_b) F_ab(h_a) rhat.
    void euler_field() {
        using K = typename Phys::kernel_type;
        const auto& gather = assembler_;  // the density pass's gather list, read in place
        const index_t n = ps_.size();
#pragma omp parallel for schedule(dynamic, 64)
        for (index_t a = 0; a < n; ++a) {
            Vec<dim, real_type> ga = Vec<dim, real_type>::Zero(), gb = Vec<dim, real_type>::Zero();
            const Vec<dim, real_type> xa = ps_.pos(a);
            for (const auto* it = gather.begin(a); it != gather.end(a); ++it) {
                const index_t b = *it;
                Vec<dim, real_type> d = xa - ps_.pos(b);
                box_.minimum_image(d);
                const real_type r = d.norm();
                if (!(r > 0)) continue;
                const real_type w = ps_.m[b] * kernel::dw_dr<K, dim>(r, ps_.h[a]) / r;
                ga += w * (ps_.euler_alpha[a] - ps_.euler_alpha[b]) * d;
                gb += w * (ps_.euler_beta[a] - ps_.euler_beta[b]) * d;
            }
            const real_type c = real_type(-1) / (ps_.omega[a] * ps_.rho[a]);
            ga *= c;
            gb *= c;
            Vec<3, real_type> B = Vec<3, real_type>::Zero();
            if constexpr (dim == 2) {
                B[0] = ga[1];
                B[1] = -ga[0];
            } else if constexpr (dim == 3) {
                B = ga.cross(gb);
            }
            for (int k = 0; k < vdim; ++k) ps_.B(a, k) = B[k];
        }
    }

    /// What the coefficient models see of particle a.
    nonideal::LocalState local_state(index_t a) const {
        return {double(ps_.rho[a]), double(ps_.u[a]), double(ps_.h[a]), double(ps_.B.row(a).matrix().norm())};
    }

    /// Sum of |eta| over the non-ideal terms in `part`.
    template <nonideal::Part part>
    real_type eta_sum(const nonideal::LocalState& st) const {
        real_type eta = 0;
        std::apply([&](const auto&... t) {
            ([&] {
                using T = std::remove_cvref_t<decltype(t)>;
                if constexpr (std::is_same_v<typename T::category, tag::nonideal>)
                    if constexpr (nonideal::in_part<T>(part)) eta += real_type(t.eta(st));
            }(), ...);
        }, phys_.terms);
        return eta;
    }

    /// min over free particles of C_nimhd h_a^2 / eta_a; infinity if every eta_a = 0.
    real_type nonideal_limit(const typename particles_type::Scalars& eta) const {
        const real_type factor = real_type(nonideal::courant_nonideal);
        real_type dt = std::numeric_limits<real_type>::infinity();
        for (index_t a = 0; a < ps_.size(); ++a) {
            if (ps_.is_fixed(a)) continue;
            if (!(eta[a] >= 0))  // a user coefficient model gave a negative or NaN diffusivity
                throw PhysicsError(detail::cat("spmhd::System: particle ", a, " has a non-ideal diffusion coefficient ",
                                               eta[a], " at t = ", t_, " (must be finite and >= 0)"));
            if (eta[a] > 0) dt = std::min(dt, factor * ps_.h[a] * ps_.h[a] / eta[a]);
        }
        return dt;
    }

    /// J_a = 1/(Omega_a rho_a) sum_b m_b (B_a - B_b) x grad_a W_ab(h_a) (difference curl, the conjugate of the
    /// symmetric curl in the induction equation, so that the non-ideal terms conserve energy: Wurster, Price &
    /// Ayliffe 2014, section 3), then D_a summed over the non-ideal terms in `part` and their total |eta|.
    template <nonideal::Part part>
    void current_density(typename particles_type::template Vectors<vdim>& Jout,
                         typename particles_type::template Vectors<vdim>& Dout, typename particles_type::Scalars& etaout) {
        Jout.resize(ps_.size(), vdim);
        Dout.resize(ps_.size(), vdim);
        etaout.resize(ps_.size());
        using K = typename Phys::kernel_type;
        const index_t n = ps_.size();
#pragma omp parallel for schedule(dynamic, 64)
        for (index_t a = 0; a < n; ++a) {
            const Vec<dim, real_type> xa = ps_.pos(a);
            const Vec<3, real_type> Ba = ps_.B.row(a).transpose().matrix();
            Vec<3, real_type> J = Vec<3, real_type>::Zero();
            neighbour_list().for_each(a, [&](index_t b) {
                Vec<dim, real_type> d = xa - ps_.pos(b);
                box_.minimum_image(d);
                const real_type r = d.norm();
                if (!(r > 0)) return;
                const real_type F = kernel::dw_dr<K, dim>(r, ps_.h[a]);
                if (F == 0) return;
                Vec<3, real_type> r3 = Vec<3, real_type>::Zero();
                r3.template head<dim>() = d / r;
                const Vec<3, real_type> B_ab = Ba - ps_.B.row(b).transpose().matrix();
                J += (ps_.m[b] * F) * B_ab.cross(r3);
            });
            J /= ps_.omega[a] * ps_.rho[a];
            const real_type Bn = Ba.norm();
            const Vec<3, real_type> Bhat = Bn > 0 ? Vec<3, real_type>(Ba / Bn) : Vec<3, real_type>::Zero();
            const nonideal::LocalState st = local_state(a);
            Vec<3, real_type> D = Vec<3, real_type>::Zero();
            std::apply([&](const auto&... t) {
                ([&] {
                    using T = std::remove_cvref_t<decltype(t)>;
                    if constexpr (std::is_same_v<typename T::category, tag::nonideal>)
                        if constexpr (nonideal::in_part<T>(part)) D += t.D(J, Bhat, st);
                }(), ...);
            }, phys_.terms);
            Jout.row(a) = J.transpose().array();
            if (ps_.is_fixed(a)) D.setZero();
            Dout.row(a) = D.transpose().array();
            etaout[a] = eta_sum<part>(st);
        }
    }

    template <class F>
    void for_each_term(F&& f) {
        std::apply([&](auto&... t) { (f(t), ...); }, phys_.terms);
    }

public:
    /// Number of particles that validation wrapped back into the periodic box.
    index_t wrapped_at_setup() const noexcept { return wrapped_; }

    // --- checkpoint/restart (io/checkpoint.hpp) ---------------------------------------------------------------
    /// The time-step state carried from one step to the next besides the particles.
    struct StepState {
        real_type time, timestep, parabolic_timestep;
        long steps;
    };
    StepState step_state() const noexcept { return {t_, dt_, dt_parabolic_, steps_}; }
    /// Restores that state (with the particles, assigned through particles()); recomputes nothing.
    void restore_step_state(const StepState& s) noexcept {
        t_ = s.time;
        dt_ = s.timestep;
        dt_parabolic_ = s.parabolic_timestep;
        steps_ = s.steps;
        drifted_ = 0;
    }
    /// The density pass's tree between builds (set_tree_rebuild_interval), for a checkpoint: the sorted keys and slot
    /// order of its last build (slot j: keys[j], particle order[j]), the positions of the last pass (in index order),
    /// its displacement and the passes since the build.  A restart that restores it (restore_tree_state) repeats the
    /// uninterrupted run bit for bit.  Empty before a first pass.
    struct TreeState {
        std::vector<std::uint64_t> keys;
        std::vector<index_t> order;
        typename particles_type::template Vectors<dim> last;
        real_type displacement = 0;
        int refreshes = 0;
    };
    TreeState tree_state() const {
        TreeState s;
        const auto n = static_cast<std::size_t>(tree_.builds() > 0 ? ps_.size() : 0);
        if (n == 0 || tree_.keys().size() != n) return s;
        s.keys = tree_.keys();
        s.order.assign(tree_.order(), tree_.order() + n);
        s.last.resize(Eigen::Index(n), dim);
        for (std::size_t j = 0; j < n; ++j)
            for (int k = 0; k < dim; ++k) s.last(tree_.index_of(j), k) = tree_.sorted_x(k)[j];
        s.displacement = tree_.displacement();
        s.refreshes = tree_refreshes_;
        return s;
    }
    /// Restores that state (after the particles, as restore_step_state).  An empty state, or one of another number
    /// of particles, leaves the tree to be built at the next pass.
    void restore_tree_state(const TreeState& s) {
        const auto n = static_cast<std::size_t>(ps_.size());
        if (n == 0 || s.keys.size() != n || s.order.size() != n || std::size_t(s.last.rows()) != n) {
            tree_refreshes_ = tree_build_every_;  // (a build at the next pass)
            return;
        }
        tree_.restore(box_, s.keys, s.order, s.last, s.displacement, tree_.leaf_size());
        tree_refreshes_ = s.refreshes;
    }

private:
    Phys phys_;
    box_type box_;
    particles_type ps_;
    neighbours::Tree<dim, real_type> tree_;  ///< Morton-ordered tree of the density pass (its leaves are the groups)
    hydro::KeptClusterRuns<dim, real_type> kept_runs_;  ///< its clusters' walks, kept while the tree is refreshed
    int tree_build_every_ = 4;  ///< set_tree_rebuild_interval
    int tree_refreshes_ = 0;    ///< density passes since the tree's last build
    neighbours::CsrList extra_;   ///< the pairs completing assembler_'s gather list to the symmetric list
    neighbours::CsrAssembler assembler_;        ///< the last density pass's gather list |r_ab| < R h_a (its buffers)
    neighbours::ListWorkspace list_workspace_;  ///< scratch of the symmetric list, kept between steps
    hydro::DensityStats dstats_;
    hydro::ForceStats fstats_;
    PhaseTimes times_;
    typename particles_type::template Vectors<vdim> J_diff_, D_diff_;  ///< super-timestepping: parabolic J and D
    typename particles_type::Scalars eta_diff_;                        ///< and their eta
    real_type t_ = 0;
    real_type dt_ = 0;
    real_type dt_parabolic_ = std::numeric_limits<real_type>::infinity();
    int reorder_every_ = 0;            ///< set_reorder_interval
    std::vector<neighbours::list_index_t> original_;  ///< original_index (empty until the first reordering)
    real_type drifted_ = 0;  ///< drift time since the last density pass (zero between steps, so not checkpointed)
    long steps_ = 0;
    index_t wrapped_ = 0;
};

}  // namespace spmhd
