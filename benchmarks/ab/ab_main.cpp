// SPDX-License-Identifier: MIT
// The driver of scripts/ab-step.sh: alternates one step of side A and one of side B (B first on odd steps) and
// prints each step's times and ratio B/A, then the median ratio over the steps after the first two.
#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

std::array<double, 5> ab_a(int nx, bool clustered);  // {step, neighbours, density, force, update}, ns/particle
std::array<double, 5> ab_b(int nx, bool clustered);

int main(int argc, char** argv) {
    if (argc != 5) {
        std::fprintf(stderr, "usage: ab NX STEPS PHASE LAYOUT (PHASE: step|neighbours|density|force|update; "
                             "LAYOUT: uniform|clustered)\n");
        return 2;
    }
    const int nx = std::atoi(argv[1]), steps = std::atoi(argv[2]);
    const std::string phase = argv[3], layout = argv[4];
    const std::array<std::string, 5> phases = {"step", "neighbours", "density", "force", "update"};
    const auto which = static_cast<std::size_t>(std::find(phases.begin(), phases.end(), phase) - phases.begin());
    if (nx < 4 || steps < 3 || which == phases.size() || (layout != "uniform" && layout != "clustered")) {
        std::fprintf(stderr, "ab: bad arguments (NX >= 4, STEPS >= 3, PHASE and LAYOUT as in the usage)\n");
        return 2;
    }
    const bool clustered = layout == "clustered";
    std::vector<double> ratios;
    for (int s = 0; s < steps; ++s) {
        double a = 0, b = 0;
        if (s % 2 == 0) {
            a = ab_a(nx, clustered)[which];
            b = ab_b(nx, clustered)[which];
        } else {
            b = ab_b(nx, clustered)[which];
            a = ab_a(nx, clustered)[which];
        }
        std::printf("step %3d  A %8.1f  B %8.1f ns/particle  B/A %.4f\n", s, a, b, b / a);
        if (s >= 2) ratios.push_back(b / a);
    }
    std::sort(ratios.begin(), ratios.end());
    const std::size_t k = ratios.size();
    const double median = k % 2 ? ratios[k / 2] : 0.5 * (ratios[k / 2 - 1] + ratios[k / 2]);
    std::printf("median B/A over steps 2..%d (%s, %s, %d^3): %.4f\n", steps - 1, phase.c_str(), layout.c_str(), nx,
                median);
    return 0;
}
