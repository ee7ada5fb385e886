// SPDX-License-Identifier: MIT
// final.csv (io::write_particles): one row per free particle in the order of the set-up (original_index), so that
// a run that reorders its particles writes the rows of one that does not, and extra columns follow their particle.
#include <catch2/catch.hpp>

#include <spmhd/io/csv.hpp>
#include <spmhd/spmhd.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {
namespace fs = std::filesystem;
using Gas = spmhd::Hydro<2, spmhd::kernel::CubicSpline, spmhd::eos::IdealGas,
                         spmhd::dissipation::Viscosity<spmhd::switches::CullenDehnen>, spmhd::dissipation::Conductivity>;

spmhd::System<Gas> sod() {  // a 2D tube with boundary particles, in the set-up's lattice order
    Gas phys;
    phys.eos.gamma = 1.4;
    auto params = spmhd::setup::sod(32);
    params.n_transverse = 16;
    return spmhd::setup::shock_tube(phys, params);
}

struct Table {
    std::string header;
    std::vector<std::vector<double>> rows;
};
Table read_csv(const std::string& path) {
    std::ifstream in(path);
    Table t;
    std::getline(in, t.header);
    for (std::string line; std::getline(in, line);) {
        std::vector<double> row;
        std::stringstream cells(line);
        for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
        t.rows.push_back(std::move(row));
    }
    return t;
}

/// final.csv of `sys` after `steps` steps, with the particle's original index as an extra column
template <class Sys>
Table final_csv(Sys sys, int steps, const std::string& name) {
    spmhd::Leapfrog lf;
    for (int i = 0; i < steps; ++i) lf.step(sys);
    std::vector<double> id(static_cast<std::size_t>(sys.particles().size()));
    for (spmhd::index_t a = 0; a < sys.particles().size(); ++a) id[std::size_t(a)] = double(sys.original_index(a));
    fs::create_directories("io_scratch/csv");
    const std::string path = "io_scratch/csv/" + name;
    spmhd::io::write_particles(path, sys, {{"id", id}});
    return read_csv(path);
}
}  // namespace

TEST_CASE("final.csv lists the particles in the set-up's order, also after they are reordered", "[io]") {
    auto moved = sod();
    moved.set_reorder_interval(1);
    const Table reordered = final_csv(std::move(moved), 4, "reordered.csv");
    const Table plain = final_csv(sod(), 4, "plain.csv");
    REQUIRE(reordered.header == plain.header);
    REQUIRE(reordered.rows.size() == plain.rows.size());
    REQUIRE(reordered.rows.size() > 200);  // (the free particles: the boundary ones are not written)
    const std::size_t id = reordered.rows[0].size() - 1;
    std::size_t unsorted = 0;
    double worst = 0;  // the largest difference of a value, relative to its column's largest magnitude
    std::vector<double> scale(id, 1e-300);
    for (const auto& row : plain.rows)
        for (std::size_t c = 0; c < id; ++c) scale[c] = std::max(scale[c], std::abs(row[c]));
    for (std::size_t r = 0; r < plain.rows.size(); ++r) {
        unsorted += r > 0 && !(reordered.rows[r][id] > reordered.rows[r - 1][id]);
        CHECK(reordered.rows[r][id] == plain.rows[r][id]);  // the same particle, row by row
        for (std::size_t c = 0; c < id; ++c)
            worst = std::max(worst, std::abs(reordered.rows[r][c] - plain.rows[r][c]) / scale[c]);
    }
    CHECK(unsorted == 0);
    // the same run up to the order in which the few extra pairs are summed (test_reorder): round-off
    CHECK(worst < 1e-10);
}
