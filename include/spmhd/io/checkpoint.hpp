// SPDX-License-Identifier: MIT
// Checkpoints for bit-exact restarts: a snapshot (so that yt and h5py open it too; its ParticleIDs give each
// particle's original index, which reordering permutes) plus /Checkpoint, which holds every ParticleData array
// verbatim (evolved, derived and switch fields alike), the time-step state of the System and named run counters
// (stepper force-evaluation counts, output numbers, ...).
// Restoring overwrites a System built from the same parameters with that state, and computes nothing but the
// density pass's tree (/Checkpoint/Tree: from the positions of its last build, System::tree_state): the next step
// starts from exactly the stored rates and timestep, so a restarted run repeats the uninterrupted one bit for bit
// (same binary; results do not depend on the thread count).
#pragma once

#include "spmhd/core/particles.hpp"
#include "spmhd/core/permutation.hpp"
#include "spmhd/io/snapshot.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace spmhd::io {

/// Calls f(name, array) for every field of ParticleData except `fixed` (a std::vector, stored separately).
template <class PS, class F>
void for_each_particle_array(PS& ps, F&& f) {
    f("x", ps.x); f("v", ps.v); f("m", ps.m); f("h", ps.h); f("u", ps.u); f("alpha", ps.alpha);
    f("Bevol", ps.Bevol); f("alphaB", ps.alphaB); f("psi", ps.psi); f("euler_alpha", ps.euler_alpha);
    f("euler_beta", ps.euler_beta); f("rho", ps.rho); f("omega", ps.omega); f("P", ps.P); f("cs", ps.cs);
    f("divv", ps.divv); f("shear2", ps.shear2); f("a", ps.a); f("du", ps.du); f("vsig", ps.vsig);
    f("switch_sum", ps.switch_sum); f("ddivv_dt", ps.ddivv_dt); f("w_self", ps.w_self); f("B", ps.B);
    f("dBevol", ps.dBevol); f("divB", ps.divB); f("gradB", ps.gradB); f("dpsi", ps.dpsi); f("ch", ps.ch);
    f("J", ps.J); f("D", ps.D); f("eta", ps.eta);
}
/// The list above has 32 Eigen arrays; a field added to ParticleData without it here would silently not be restored.
static_assert(sizeof(ParticleData<3, 3, double>) ==
                  32 * sizeof(ParticleData<3, 3, double>::Scalars) + sizeof(std::vector<std::uint8_t>),
              "spmhd::io::checkpoint: ParticleData has changed: add the new field to for_each_particle_array");

/// The state besides the particles: the System's time-step state and named counters of the run.
struct CheckpointState {
    double time = 0, timestep = 0, parabolic_timestep = 0;
    long long steps = 0;
    std::map<std::string, double> counters;  ///< e.g. "stepper:force_evaluations", "run:next_snapshot"
};

/// A checkpoint read back: the particles of a Dim/VDim run, its state, parameters and the composed type.
template <int Dim, int VDim>
struct Checkpoint {
    ParticleData<Dim, VDim, double> particles;
    CheckpointState state;
    std::map<std::string, std::string> parameters;  ///< /Parameters (the run configuration)
    std::string physics;                            ///< /Code/Physics: the composed type
    /// Each particle's index at the System's construction (/PartType0/ParticleIDs - 1), which a run that reorders
    /// its particles (System::set_reorder_interval) has permuted.
    std::vector<index_t> original_index;
    /// The density pass's tree between builds (/Checkpoint/Tree: System::TreeState; empty rows in a checkpoint
    /// without it, whose restart then builds the tree afresh).
    std::vector<std::uint64_t> tree_keys;
    std::vector<index_t> tree_order;
    Eigen::Array<double, Eigen::Dynamic, Dim> tree_last;
    double tree_displacement = 0;
    int tree_refreshes = 0;
};

/// Write sys and `state` to `path` (atomically, as write_snapshot).
template <class Sys>
void write_checkpoint(const std::string& path, const Sys& sys, const CheckpointState& state, const RunInfo& info = {}) {
    detail::atomic_write(path, [&](hid_t file) {
        detail::write_snapshot_groups(file, sys, info);
        auto g = h5::create_group(file, "Checkpoint");
        h5::write_attribute(g.id(), "Time", state.time);
        h5::write_attribute(g.id(), "Timestep", state.timestep);
        h5::write_attribute(g.id(), "ParabolicTimestep", state.parabolic_timestep);
        h5::write_attribute(g.id(), "Steps", std::int64_t(state.steps));
        h5::write_attribute(g.id(), "Dimension", std::int64_t(Sys::dim));
        h5::write_attribute(g.id(), "VectorComponents", std::int64_t(Sys::vdim));
        h5::write_attribute(g.id(), "Physics", type_name<typename Sys::physics_type>());
        auto c = h5::create_group(g.id(), "Counters");
        for (const auto& [k, v] : state.counters) h5::write_attribute(c.id(), k, v);
        auto p = h5::create_group(g.id(), "Particles");
        const auto& ps = sys.particles();
        for_each_particle_array(ps, [&](const char* name, const auto& arr) {
            // row-major copy of the N x k column-major array, every bit kept (a released, empty field as zeros)
            const std::size_t n = std::size_t(ps.size()), k = std::size_t(arr.cols());
            std::vector<double> buf(n * k, 0.0);
            if (arr.rows() > 0)
                for (std::size_t i = 0; i < n; ++i)
                    for (std::size_t j = 0; j < k; ++j) buf[i * k + j] = arr(Eigen::Index(i), Eigen::Index(j));
            h5::write_dataset(p.id(), name, buf.data(), n, k);
        });
        h5::write_dataset(p.id(), "fixed", ps.fixed.data(), ps.fixed.size(), 1);
        // the density pass's tree between builds (System::tree_state), so that a restart repeats its passes
        const auto tree = sys.tree_state();
        auto t = h5::create_group(g.id(), "Tree");
        h5::write_attribute(t.id(), "Displacement", double(tree.displacement));
        h5::write_attribute(t.id(), "Refreshes", std::int64_t(tree.refreshes));
        h5::write_dataset(t.id(), "Keys", tree.keys.data(), tree.keys.size(), 1);
        std::vector<std::uint64_t> order(tree.order.begin(), tree.order.end());
        h5::write_dataset(t.id(), "Order", order.data(), order.size(), 1);
        const std::size_t n = std::size_t(tree.last.rows()), k = std::size_t(Sys::dim);
        std::vector<double> last(n * k);
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = 0; j < k; ++j) last[i * k + j] = double(tree.last(Eigen::Index(i), Eigen::Index(j)));
        h5::write_dataset(t.id(), "LastPositions", last.data(), n, k);
    });
}

/// Read a checkpoint of a Dim/VDim run.  Refuses (h5::Error naming the file and item) a missing, truncated or
/// corrupt file, a snapshot that is not a checkpoint, other dimensions, and arrays of the wrong shape.
template <int Dim, int VDim>
Checkpoint<Dim, VDim> read_checkpoint(const std::string& path) {
    Checkpoint<Dim, VDim> ck;
    auto file = h5::open_file(path);
    const std::string where = "checkpoint '" + path + "'";
    if (!h5::exists(file.id(), "Checkpoint"))
        throw h5::Error("spmhd::io: '" + path + "' has no /Checkpoint group: a snapshot, not a checkpoint");
    auto g = h5::open_group(file.id(), "Checkpoint", path);
    const int dim = int(h5::read_scalar_attribute<std::int64_t>(g.id(), "Dimension", where));
    const int vdim = int(h5::read_scalar_attribute<std::int64_t>(g.id(), "VectorComponents", where));
    if (dim != Dim || vdim != VDim)
        throw h5::Error("spmhd::io: " + where + " is of a " + std::to_string(dim) + "D run with " +
                        std::to_string(vdim) + " vector components, this run is " + std::to_string(Dim) + "D with " +
                        std::to_string(VDim));
    ck.physics = h5::read_string_attribute(g.id(), "Physics", where);
    auto& st = ck.state;
    st.time = h5::read_scalar_attribute<double>(g.id(), "Time", where);
    st.timestep = h5::read_scalar_attribute<double>(g.id(), "Timestep", where);
    st.parabolic_timestep = h5::read_scalar_attribute<double>(g.id(), "ParabolicTimestep", where);
    st.steps = h5::read_scalar_attribute<std::int64_t>(g.id(), "Steps", where);
    {
        auto c = h5::open_group(g.id(), "Counters", path);
        for (const auto& k : h5::attribute_names(c.id())) st.counters[k] = h5::read_scalar_attribute<double>(c.id(), k, where);
    }
    auto p = h5::open_group(g.id(), "Particles", path);
    const auto fixed = h5::read_dataset<std::uint8_t>(p.id(), "fixed", where, {h5::Expect::any_rows, 1});
    const auto n = Eigen::Index(fixed.rows);
    ck.particles.resize(n);
    ck.particles.fixed = fixed.values;
    for_each_particle_array(ck.particles, [&](const char* name, auto& arr) {
        const auto a = h5::read_dataset<double>(p.id(), name, where, {fixed.rows, std::size_t(arr.cols())});
        if (Eigen::Index(a.cols) != arr.cols())
            throw h5::Error("spmhd::io: " + where + ": array '" + name + "' is " + std::to_string(a.rows) + " x " +
                            std::to_string(a.cols) + ", expected " + std::to_string(n) + " x " + std::to_string(arr.cols()));
        for (Eigen::Index i = 0; i < n; ++i)
            for (Eigen::Index j = 0; j < arr.cols(); ++j) arr(i, j) = a(std::size_t(i), std::size_t(j));
    });
    {  // the particles' ids: 1 .. n, each once
        auto pt = h5::open_group(file.id(), "PartType0", path);
        const auto ids = h5::read_dataset<std::uint64_t>(pt.id(), "ParticleIDs", where, {fixed.rows, 1});
        if (const std::size_t i = first_not_in_permutation(ids.values.data(), fixed.rows, std::uint64_t(1));
            i < fixed.rows) {
            const std::uint64_t id = ids.values[i];
            throw h5::Error("spmhd::io: " + where + ": /PartType0/ParticleIDs holds " + std::to_string(id) +
                            " for particle " + std::to_string(i) +
                            (id < 1 || id > fixed.rows ? ", outside 1 .. " + std::to_string(fixed.rows)
                                                       : std::string(", a second time")) +
                            " (the ids of a checkpoint are 1 .. N, each once)");
        }
        ck.original_index.resize(fixed.rows);
        for (std::size_t i = 0; i < fixed.rows; ++i) ck.original_index[i] = index_t(ids.values[i] - 1);
    }
    if (h5::exists(g.id(), "Tree")) {  // (absent from checkpoints of earlier versions: the tree is then built anew)
        auto t = h5::open_group(g.id(), "Tree", path);
        ck.tree_displacement = h5::read_scalar_attribute<double>(t.id(), "Displacement", where);
        ck.tree_refreshes = int(h5::read_scalar_attribute<std::int64_t>(t.id(), "Refreshes", where));
        const auto keys = h5::read_dataset<std::uint64_t>(t.id(), "Keys", where, {h5::Expect::any_rows, 1});
        const auto order = h5::read_dataset<std::uint64_t>(t.id(), "Order", where, {keys.rows, 1});
        const auto last = h5::read_dataset<double>(t.id(), "LastPositions", where, {keys.rows, std::size_t(Dim)});
        if (keys.rows != 0) {
            // a permutation of the particles, sorted by (key, particle): anything else is not a build's
            const auto bad = [&](const std::string& what) {
                return h5::Error("spmhd::io: " + where + ": /Checkpoint/Tree " + what);
            };
            if (keys.rows != fixed.rows)
                throw bad("holds " + std::to_string(keys.rows) + " keys for " + std::to_string(fixed.rows) + " particles");
            if (first_not_in_permutation(order.values.data(), keys.rows, std::uint64_t(0)) < keys.rows)
                throw bad("Order is not a permutation of the particles 0 .. N-1");
            for (std::size_t j = 1; j < keys.rows; ++j)
                if (keys.values[j] < keys.values[j - 1] ||
                    (keys.values[j] == keys.values[j - 1] && order.values[j] < order.values[j - 1]))
                    throw bad("Keys are not sorted by (key, particle) at slot " + std::to_string(j));
            ck.tree_keys = keys.values;
            ck.tree_order.assign(order.values.begin(), order.values.end());
            ck.tree_last.resize(Eigen::Index(keys.rows), Dim);
            for (std::size_t i = 0; i < keys.rows; ++i)
                for (std::size_t j = 0; j < std::size_t(Dim); ++j) ck.tree_last(Eigen::Index(i), Eigen::Index(j)) = last(i, j);
        }
    }
    if (h5::exists(file.id(), "Parameters")) {
        auto pg = h5::open_group(file.id(), "Parameters", path);
        for (const auto& k : h5::attribute_names(pg.id()))
            ck.parameters[k] = h5::read_string_attribute(pg.id(), k, where + " /Parameters");
    }
    return ck;
}

/// Put a checkpoint's state into sys, which must have been built with the same composed Physics (checked by type
/// name) and the same number of particles.  Nothing is recomputed but the density pass's tree (System::TreeState).
template <class Sys>
void restore(Sys& sys, const Checkpoint<Sys::dim, Sys::vdim>& ck, const std::string& path = "checkpoint") {
    const std::string mine = type_name<typename Sys::physics_type>();
    if (ck.physics != mine)
        throw h5::Error("spmhd::io: " + path + " was written by another physics composition:\n  checkpoint: " +
                        ck.physics + "\n  this run:   " + mine);
    if (ck.particles.size() != sys.particles().size())
        throw h5::Error("spmhd::io: " + path + " holds " + std::to_string(ck.particles.size()) +
                        " particles, this run set up " + std::to_string(sys.particles().size()));
    sys.particles() = ck.particles;
    if constexpr (!Sys::physics_type::nonideal) sys.particles().release_nonideal_fields();  // as System's constructor
    if constexpr (!Sys::physics_type::euler_potentials) sys.particles().release_euler_potentials();
    sys.restore_step_state({ck.state.time, ck.state.timestep, ck.state.parabolic_timestep, long(ck.state.steps)});
    if (!ck.original_index.empty()) sys.restore_original_indices(ck.original_index);
    typename Sys::TreeState tree;
    tree.keys = ck.tree_keys;
    tree.order.assign(ck.tree_order.begin(), ck.tree_order.end());
    tree.last = ck.tree_last.template cast<typename Sys::real_type>();
    tree.displacement = typename Sys::real_type(ck.tree_displacement);
    tree.refreshes = ck.tree_refreshes;
    sys.restore_tree_state(tree);  // (an empty one: the tree is built at the next pass)
}

}  // namespace spmhd::io
