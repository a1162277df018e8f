// The variable-step AB2 weights: forward Euler without history; with history
// exact for a right-hand side linear in t (so y = t^2 / 2 is integrated
// without error over uneven steps), and second order for y' = y.
#include "core/base/Ab2.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace cubefsi;

TEST_CASE("no history is forward Euler") {
    const Ab2Weights w = ab2Weights(0.1, 0.0);
    CHECK(w.current == 1.0);
    CHECK(w.previous == 0.0);
}

TEST_CASE("equal steps give the classical weights 3/2 and 1/2") {
    const Ab2Weights w = ab2Weights(0.25, 0.25);
    CHECK(w.current == 1.5);
    CHECK(w.previous == 0.5);
}

TEST_CASE("uneven steps integrate a linear right-hand side exactly") {
    const std::vector<double> steps{0.1, 0.37, 0.05, 0.2, 0.011, 0.4};
    double t = steps[0];
    double y = 0.5 * t * t; // the first step taken exactly
    double dtPrev = steps[0];
    for (std::size_t n = 1; n < steps.size(); ++n) {
        const double dt = steps[n];
        const Ab2Weights w = ab2Weights(dt, dtPrev);
        y += dt * (w.current * t - w.previous * (t - dtPrev)); // f(t) = t
        t += dt;
        dtPrev = dt;
    }
    CHECK(y == Approx(0.5 * t * t).epsilon(1e-14));
}

TEST_CASE("second order on y' = y with steps alternating in size") {
    auto error = [](int n) {
        const double dts[2] = {0.6 / n, 1.4 / n}; // pairs of uneven steps, t = 0..1
        double t = dts[0], y = std::exp(t), yPrev = 1.0, dtPrev = dts[0];
        for (int s = 1; s < 2 * n; ++s) {
            const double dt = dts[s % 2];
            const Ab2Weights w = ab2Weights(dt, dtPrev);
            const double next = y + dt * (w.current * y - w.previous * yPrev);
            yPrev = y;
            y = next;
            t += dt;
            dtPrev = dt;
        }
        return std::abs(y - std::exp(t));
    };
    const double order = std::log2(error(100) / error(200));
    CHECK(order == Approx(2.0).margin(0.1));
}
