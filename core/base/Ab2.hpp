// Adams–Bashforth 2 with a variable step, the one time integrator of the
// explicit terms (the fluid's advection and stress, the particles' motion):
//   y^{n+1} = y^n + dt (b0 f^n − b1 f^{n−1}),  b0 = 1 + r/2, b1 = r/2,
//   r = dt / dt_prev,
// and forward Euler (b0 = 1, b1 = 0) on the first step, when there is no
// f^{n−1} (dtPrev <= 0).
#pragma once

#include "core/base/Types.hpp"

namespace cubefsi {

struct Ab2Weights {
    Real current;  // b0, on f^n
    Real previous; // b1, on f^{n-1} (subtracted)
};

inline Ab2Weights ab2Weights(Real dt, Real dtPrev) {
    if (dtPrev <= 0.0) {
        return {1.0, 0.0};
    }
    const Real ratio = dt / dtPrev;
    return {1.0 + 0.5 * ratio, 0.5 * ratio};
}

} // namespace cubefsi
