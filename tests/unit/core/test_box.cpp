// SPDX-License-Identifier: MIT
// Box (core/box.hpp): the minimum image as a branch (minimum_image) and as selects (minimum_image_select with
// image_periods) agree, are antisymmetric, leave open directions alone, and bring every separation within half a
// period.
#include <catch2/catch.hpp>

#include <spmhd/core/box.hpp>

#include <cmath>
#include <random>

using spmhd::Box;
using spmhd::minimum_image_select;
using spmhd::Vec;

TEST_CASE("Box: minimum_image_select gives minimum_image's separations, in open and periodic directions",
          "[core][box]") {
    Box<3> box = Box<3>::open(Vec<3, double>(-1.0, 0.0, 2.0), Vec<3, double>(1.0, 0.5, 5.0));
    box.periodic = {true, false, true};
    double L[3], half_L[3];
    box.image_periods(L, half_L);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int trial = 0; trial < 2000; ++trial) {
        Vec<3, double> d;
        for (int k = 0; k < 3; ++k) d[k] = u(rng) * box.length(k);  // separations of two points inside the box
        Vec<3, double> want = d;
        box.minimum_image(want);
        for (int k = 0; k < 3; ++k) {
            const double got = minimum_image_select(d[k], L[k], half_L[k]);
            REQUIRE(got == want[k]);
            REQUIRE(minimum_image_select(-d[k], L[k], half_L[k]) == -got);  // antisymmetric, exactly
            if (box.periodic[static_cast<std::size_t>(k)]) REQUIRE(std::abs(got) <= 0.5 * box.length(k));
            else REQUIRE(got == d[k]);
        }
    }
}

TEST_CASE("Box: image_periods with a direction mask takes images only where asked", "[core][box]") {
    const Box<2> box = Box<2>::fully_periodic(Vec<2, double>(0, 0), Vec<2, double>(1, 2));
    double L[2], half_L[2];
    box.image_periods(L, half_L, {false, true});
    REQUIRE(L[0] == 1.0);
    REQUIRE(L[1] == 2.0);
    REQUIRE(std::isinf(half_L[0]));
    REQUIRE(half_L[1] == 1.0);
    REQUIRE(minimum_image_select(0.9, L[0], half_L[0]) == 0.9);  // no image in x, although the box is periodic there
    REQUIRE(minimum_image_select(1.5, L[1], half_L[1]) == Approx(-0.5).margin(1e-15));
    REQUIRE(minimum_image_select(-1.5, L[1], half_L[1]) == Approx(0.5).margin(1e-15));
    REQUIRE(minimum_image_select(0.7, L[1], half_L[1]) == 0.7);
}
