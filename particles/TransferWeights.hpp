// TransferWeights: the one-dimensional tent stencil shared by every
// particle <-> mesh kernel of Transfer.cpp. Along one axis, nodes sit at
// integer positions t = s - shift, where s = (x - cubeLo) / h is the particle
// position in cell units (shift = 1/2 for cell centres, 0 along the normal of
// a face family). A particle has weight 1 - f on node i0 and f on node i0 + 1
// (a tent of support one cell each side, i.e. linear interpolation).
// Header-only, local, no allocation. The quadratic B-spline below is the
// smoother alternative for the volume-fraction deposit.
#pragma once

#include "core/base/Types.hpp"

namespace cubefsi {

// floor(t) as an int for the clamped positions below (|t| <= n + 1): the
// same value as std::floor, without its library call in the per-particle loops.
inline int floorToInt(Real t) {
    const int i = static_cast<int>(t); // truncates towards zero
    return t < static_cast<Real>(i) ? i - 1 : i;
}

struct AxisStencil {
    int i0 = 0;   // first node (cell or face index in the cube's block)
    Real f = 0.0; // weight of node i0 + 1; node i0 has 1 - f
};

// s is clamped to [0, n] first (a set's particles lie in their cube; the clamp
// only absorbs round-off and keeps every stencil inside ghost layer 1, even for
// a NaN). maxBase caps i0 so that a particle exactly on the cube's high face
// uses nodes (maxBase, maxBase + 1) with f = 1 instead of reaching a second
// ghost layer: pass n - 1 in both cases (for cells floor(n - 1/2) = n - 1
// already; for faces s = n would give n otherwise).
inline AxisStencil axisStencil(Real x, Real lo, Real invH, Real shift, Real n, int maxBase) {
    Real s = (x - lo) * invH;
    s = s > 0.0 ? s : 0.0; // written so that NaN maps to 0
    s = s < n ? s : n;
    const Real t = s - shift;
    int i = floorToInt(t);
    i = i < maxBase ? i : maxBase;
    return AxisStencil{i, t - static_cast<Real>(i)};
}

// Quadratic B-spline stencil of cell-centred nodes along one axis: weights of
// cells i0, i0 + 1, i0 + 2, where i0 + 1 is the cell holding the particle and
// xi in [-1/2, 1/2] its offset from that centre: (1/2 - xi)^2 / 2,
// 3/4 - xi^2, (1/2 + xi)^2 / 2 (they sum to 1). Support 3/2 cells each side
// of a node, still inside ghost layer 1 (i0 >= -1, i0 + 2 <= n).
struct QuadraticAxisStencil {
    int i0 = 0;
    Real w[3] = {0.0, 0.0, 0.0};
};

inline QuadraticAxisStencil quadraticCellStencil(Real x, Real lo, Real invH, Real n) {
    Real s = (x - lo) * invH;
    s = s > 0.0 ? s : 0.0; // NaN maps to 0
    s = s < n ? s : n;
    int c = floorToInt(s);
    const int last = static_cast<int>(n) - 1;
    c = c < last ? c : last;
    const Real xi = s - (static_cast<Real>(c) + 0.5);
    QuadraticAxisStencil st;
    st.i0 = c - 1;
    st.w[0] = 0.5 * (0.5 - xi) * (0.5 - xi);
    st.w[1] = 0.75 - xi * xi;
    st.w[2] = 0.5 * (0.5 + xi) * (0.5 + xi);
    return st;
}

} // namespace cubefsi
