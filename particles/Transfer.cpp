#include "particles/Transfer.hpp"

#include "core/base/Error.hpp"
#include "cube/CellLoops.hpp"
#include "particles/TransferWeights.hpp"

#include <algorithm>
#include <array>
#include <string>

namespace cubefsi {

namespace {

// What every per-set kernel needs about its cube.
struct CubeGeometry {
    Vec3 lo;
    Real invH;
    Real n;
    int maxBase; // n - 1
};

// Node shift per axis: cell centres at s = i + 1/2, family-a faces at s_a = i.
std::array<Real, 3> nodeShift(int faceAxis) {
    std::array<Real, 3> shift{0.5, 0.5, 0.5};
    if (faceAxis >= 0) {
        shift[static_cast<std::size_t>(faceAxis)] = 0.0;
    }
    return shift;
}

// Offset of corner c (bit a set: node i0 + 1 along axis a) from the base node.
template <int Dim> std::array<std::ptrdiff_t, (1 << Dim)> cornerOffsets(int sy, int sz) {
    std::array<std::ptrdiff_t, (1 << Dim)> off{};
    for (int c = 0; c < (1 << Dim); ++c) {
        off[static_cast<std::size_t>(c)] = (c & 1) +
                                           ((c >> 1) & 1) * static_cast<std::ptrdiff_t>(sy) +
                                           ((c >> 2) & 1) * static_cast<std::ptrdiff_t>(sz);
    }
    return off;
}

// The stencils of one particle along the first Dim axes.
template <int Dim> struct ParticleStencil {
    std::array<AxisStencil, 3> axis;
    std::ptrdiff_t base = 0; // block offset of the base node from the origin
};

template <int Dim>
ParticleStencil<Dim> stencilOf(const Real* const* x, std::size_t p, const CubeGeometry& g,
                               const std::array<Real, 3>& shift, int sy, int sz) {
    ParticleStencil<Dim> st;
    for (int a = 0; a < Dim; ++a) {
        const auto ua = static_cast<std::size_t>(a);
        st.axis[ua] = axisStencil(x[ua][p], g.lo[a], g.invH, shift[ua], g.n, g.maxBase);
    }
    st.base = st.axis[0].i0 + static_cast<std::ptrdiff_t>(sy) * st.axis[1].i0;
    if constexpr (Dim == 3) {
        st.base += static_cast<std::ptrdiff_t>(sz) * st.axis[2].i0;
    }
    return st;
}

// Tensor-product weights of the 2^Dim corners, in cornerOffsets order, times scale.
template <int Dim>
std::array<Real, (1 << Dim)> cornerWeights(const ParticleStencil<Dim>& st, Real scale) {
    std::array<Real, (1 << Dim)> w{};
    for (int c = 0; c < (1 << Dim); ++c) {
        Real v = scale;
        for (int a = 0; a < Dim; ++a) {
            const Real f = st.axis[static_cast<std::size_t>(a)].f;
            v *= ((c >> a) & 1) ? f : 1.0 - f;
        }
        w[static_cast<std::size_t>(c)] = v;
    }
    return w;
}

std::array<const Real*, 3> positionArrays(const ParticleSet& set) {
    return {set.x(0).data(), set.x(1).data(), set.x(2).data()};
}

// One component at every particle of a set, as nested lerps v0 + f (v1 - v0):
// a constant field comes out bitwise, whatever the fractions.
template <int Dim>
void interpolateSet(const ParticleSet& set, const CubeGeometry& g, const std::array<Real, 3>& shift,
                    ConstFieldView v, std::span<Real> out) {
    const std::array<const Real*, 3> x = positionArrays(set);
    const std::ptrdiff_t sy = v.sy;
    const std::ptrdiff_t sz = v.sz;
    const std::size_t count = set.size();
    for (std::size_t p = 0; p < count; ++p) {
        const ParticleStencil<Dim> st = stencilOf<Dim>(x.data(), p, g, shift, v.sy, v.sz);
        const Real fx = st.axis[0].f;
        const Real fy = st.axis[1].f;
        const Real* q = v.origin + st.base;
        const Real a0 = q[0] + fx * (q[1] - q[0]);
        const Real a1 = q[sy] + fx * (q[sy + 1] - q[sy]);
        const Real b0 = a0 + fy * (a1 - a0);
        if constexpr (Dim == 2) {
            out[p] = b0;
        } else {
            const Real* r = q + sz;
            const Real c0 = r[0] + fx * (r[1] - r[0]);
            const Real c1 = r[sy] + fx * (r[sy + 1] - r[sy]);
            const Real b1 = c0 + fy * (c1 - c0);
            out[p] = b0 + st.axis[2].f * (b1 - b0);
        }
    }
}

// One face-velocity component at every particle of a set, each corner's
// weight w times (psi + floor), psi the face's solid fraction (the mean of
// its two cells' phi, clipped to [0, 1]). Written as v0 + sum W (v - v0) /
// sum W, so a constant field comes out bitwise.
template <int Dim>
void interpolateSolidWeightedSet(const ParticleSet& set, const CubeGeometry& g, int axis,
                                 ConstFieldView v, ConstFieldView phi, std::span<Real> out) {
    constexpr int kCorners = 1 << Dim;
    const std::array<Real, 3> shift = nodeShift(axis);
    const std::array<const Real*, 3> x = positionArrays(set);
    const auto off = cornerOffsets<Dim>(v.sy, v.sz);
    const std::ptrdiff_t across =
        axis == 0 ? 1 : (axis == 1 ? v.sy : v.sz); // to the face's lower cell
    const std::size_t count = set.size();
    for (std::size_t p = 0; p < count; ++p) {
        const ParticleStencil<Dim> st = stencilOf<Dim>(x.data(), p, g, shift, v.sy, v.sz);
        const std::array<Real, kCorners> w = cornerWeights<Dim>(st, 1.0);
        const Real v0 = v.origin[st.base];
        Real total = 0.0;
        Real sum = 0.0;
        for (std::size_t c = 0; c < static_cast<std::size_t>(kCorners); ++c) {
            const std::ptrdiff_t at = st.base + off[c];
            const Real psi = 0.5 * (std::clamp(phi.origin[at], 0.0, 1.0) +
                                    std::clamp(phi.origin[at - across], 0.0, 1.0));
            const Real weight = w[c] * (psi + ParticleTransfer::kSolidFaceFloor);
            total += weight;
            sum += weight * (v.origin[at] - v0);
        }
        out[p] = v0 + sum / total;
    }
}

// Masked cell interpolation of ncomp components (component c at
// field[c * blockStride]); returns the particles without a valid cell.
template <int Dim>
long long interpolateMaskedSet(const ParticleSet& set, const CubeGeometry& g, const Real* field,
                               std::ptrdiff_t blockStride, int ncomp, ConstFieldView mask,
                               std::span<const std::span<Real>> out) {
    constexpr int kCorners = 1 << Dim;
    const std::array<Real, 3> shift = nodeShift(kCellCentred);
    const std::array<const Real*, 3> x = positionArrays(set);
    const auto off = cornerOffsets<Dim>(mask.sy, mask.sz);
    const std::size_t count = set.size();
    long long flagged = 0;
    for (std::size_t p = 0; p < count; ++p) {
        const ParticleStencil<Dim> st = stencilOf<Dim>(x.data(), p, g, shift, mask.sy, mask.sz);
        std::array<Real, kCorners> w = cornerWeights<Dim>(st, 1.0);
        Real total = 0.0;
        int ref = -1;
        for (int c = 0; c < kCorners; ++c) {
            const auto uc = static_cast<std::size_t>(c);
            w[uc] = mask.origin[st.base + off[uc]] > 0.5 ? w[uc] : 0.0;
            total += w[uc];
            // The heaviest valid corner is the reference (first one on ties).
            if (w[uc] > 0.0 && (ref < 0 || w[uc] > w[static_cast<std::size_t>(ref)])) {
                ref = c;
            }
        }
        if (ref < 0) {
            ++flagged;
            for (int comp = 0; comp < ncomp; ++comp) {
                out[static_cast<std::size_t>(comp)][p] = 0.0;
            }
            continue;
        }
        const Real inv = 1.0 / total;
        for (int comp = 0; comp < ncomp; ++comp) {
            const Real* q = field + comp * blockStride + st.base;
            const Real vRef = q[off[static_cast<std::size_t>(ref)]];
            Real sum = 0.0;
            for (int c = 0; c < kCorners; ++c) {
                const auto uc = static_cast<std::size_t>(c);
                sum += w[uc] * (q[off[uc]] - vRef);
            }
            out[static_cast<std::size_t>(comp)][p] = vRef + sum * inv;
        }
    }
    return flagged;
}

// Adds V_p w (and V_p w q_p per component) of every particle of the set.
template <int Dim>
void depositSet(const ParticleSet& set, const CubeGeometry& g, const std::array<Real, 3>& shift,
                const BodySelection& select, Real* weight, int sy, int sz,
                std::span<const Real* const> q, std::span<Real* const> values) {
    constexpr int kCorners = 1 << Dim;
    const std::array<const Real*, 3> x = positionArrays(set);
    const Real* volume = set.volume().data();
    const int* bodies = set.bodies().data();
    const auto off = cornerOffsets<Dim>(sy, sz);
    const std::size_t ncomp = q.size();
    const std::size_t count = set.size();
    for (std::size_t p = 0; p < count; ++p) {
        if (!select.takes(bodies[p])) {
            continue;
        }
        const ParticleStencil<Dim> st = stencilOf<Dim>(x.data(), p, g, shift, sy, sz);
        const std::array<Real, kCorners> w = cornerWeights<Dim>(st, volume[p]);
        Real* wOut = weight + st.base;
        for (int c = 0; c < kCorners; ++c) {
            wOut[off[static_cast<std::size_t>(c)]] += w[static_cast<std::size_t>(c)];
        }
        for (std::size_t comp = 0; comp < ncomp; ++comp) {
            const Real qp = q[comp][p];
            Real* vOut = values[comp] + st.base;
            for (int c = 0; c < kCorners; ++c) {
                vOut[off[static_cast<std::size_t>(c)]] += w[static_cast<std::size_t>(c)] * qp;
            }
        }
    }
}

// Adds V_p w of every particle of the set with quadratic B-spline weights
// (3^Dim cells, inside ghost layer 1).
template <int Dim>
void depositQuadraticSet(const ParticleSet& set, const CubeGeometry& g, const BodySelection& select,
                         Real* weight, std::ptrdiff_t sy, std::ptrdiff_t sz) {
    const std::array<const Real*, 3> x = positionArrays(set);
    const Real* volume = set.volume().data();
    const int* bodies = set.bodies().data();
    const std::size_t count = set.size();
    for (std::size_t p = 0; p < count; ++p) {
        if (!select.takes(bodies[p])) {
            continue;
        }
        QuadraticAxisStencil st[3];
        for (int a = 0; a < Dim; ++a) {
            st[a] = quadraticCellStencil(x[static_cast<std::size_t>(a)][p], g.lo[a], g.invH, g.n);
        }
        const int nk = Dim == 3 ? 3 : 1;
        const std::ptrdiff_t k0 = Dim == 3 ? st[2].i0 : 0;
        for (int dk = 0; dk < nk; ++dk) {
            const Real wz = volume[p] * (Dim == 3 ? st[2].w[dk] : 1.0);
            for (int dj = 0; dj < 3; ++dj) {
                const Real wyz = wz * st[1].w[dj];
                Real* row = weight + (k0 + dk) * sz + (st[1].i0 + dj) * sy + st[0].i0;
                row[0] += wyz * st[0].w[0];
                row[1] += wyz * st[0].w[1];
                row[2] += wyz * st[0].w[2];
            }
        }
    }
}

// Calls fn(i, j, k) for every index of the plane `at` along `axis`, over the
// full block (ghosts included) or only the interior along the other axes.
template <class Fn>
void forPlane(const CubeLayout& layout, int axis, int at, bool ghosts, Fn&& fn) {
    int lo[3];
    int hi[3];
    for (int a = 0; a < 3; ++a) {
        if (a >= layout.dim) {
            lo[a] = 0;
            hi[a] = 1;
        } else {
            lo[a] = ghosts ? -layout.ghost : 0;
            hi[a] = ghosts ? layout.n + layout.ghost : layout.n;
        }
    }
    lo[axis] = at;
    hi[axis] = at + 1;
    forEachCellInBox(lo, hi, fn);
}

// (i, j, k) with index `axis` replaced by `value`.
inline void withIndex(int& i, int& j, int& k, int axis, int value) {
    if (axis == 0) {
        i = value;
    } else if (axis == 1) {
        j = value;
    } else {
        k = value;
    }
}

} // namespace

// -------------------------------------------------------------- ParticleTransfer

ParticleTransfer::ParticleTransfer(const CubeGrid& grid, const Partition& partition)
    : m_grid(grid), m_partition(partition) {}

void ParticleTransfer::checkField(const Field& field, const char* what, int minComponents) const {
    const CubeLayout& layout = field.layout();
    if (layout.dim != m_grid.dimension() || layout.n != m_grid.cellsPerCube() || layout.ghost < 1 ||
        field.numCubes() != m_partition.numMyCubes() || field.numComponents() < minComponents) {
        throw InternalError(std::string("ParticleTransfer::") + what + ": field '" + field.name() +
                            "' does not fit the grid, the partition or the kernel");
    }
}

void ParticleTransfer::checkParticles(const ParticleContainer& particles, const char* what) const {
    if (!particles.matches(m_partition)) {
        throw InternalError(std::string("ParticleTransfer::") + what +
                            ": the particle container does not match the partition");
    }
}

namespace {

CubeGeometry geometryOf(const CubeGrid& grid, int cube) {
    return CubeGeometry{grid.cubeLo(cube), 1.0 / grid.dx(), static_cast<Real>(grid.cellsPerCube()),
                        grid.cellsPerCube() - 1};
}

} // namespace

void ParticleTransfer::interpolateFaceVelocity(const Field& faceVelocity,
                                               const ParticleContainer& particles,
                                               ParticleValues& out) const {
    const int dim = m_grid.dimension();
    checkField(faceVelocity, "interpolateFaceVelocity", dim);
    checkParticles(particles, "interpolateFaceVelocity");
    out.resize(particles, dim);
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& set = particles.set(l);
        const CubeGeometry g = geometryOf(m_grid, particles.cube(l));
        for (int a = 0; a < dim; ++a) {
            if (dim == 2) {
                interpolateSet<2>(set, g, nodeShift(a), faceVelocity.view(l, a), out.values(l, a));
            } else {
                interpolateSet<3>(set, g, nodeShift(a), faceVelocity.view(l, a), out.values(l, a));
            }
        }
    }
}

void ParticleTransfer::interpolateFaceVelocitySolidWeighted(const Field& faceVelocity,
                                                            const Field& solidFraction,
                                                            const ParticleContainer& particles,
                                                            ParticleValues& out) const {
    const int dim = m_grid.dimension();
    checkField(faceVelocity, "interpolateFaceVelocitySolidWeighted", dim);
    checkField(solidFraction, "interpolateFaceVelocitySolidWeighted", 1);
    checkParticles(particles, "interpolateFaceVelocitySolidWeighted");
    if (faceVelocity.layout().ghost != solidFraction.layout().ghost) {
        throw InternalError(
            "interpolateFaceVelocitySolidWeighted: the face velocity and the solid fraction "
            "must share a layout");
    }
    out.resize(particles, dim);
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& set = particles.set(l);
        const CubeGeometry g = geometryOf(m_grid, particles.cube(l));
        const ConstFieldView phi = solidFraction.view(l, 0);
        for (int a = 0; a < dim; ++a) {
            if (dim == 2) {
                interpolateSolidWeightedSet<2>(set, g, a, faceVelocity.view(l, a), phi,
                                               out.values(l, a));
            } else {
                interpolateSolidWeightedSet<3>(set, g, a, faceVelocity.view(l, a), phi,
                                               out.values(l, a));
            }
        }
    }
}

void ParticleTransfer::interpolateCells(const Field& field, const ParticleContainer& particles,
                                        ParticleValues& out) const {
    checkField(field, "interpolateCells", 1);
    checkParticles(particles, "interpolateCells");
    const int ncomp = field.numComponents();
    const std::array<Real, 3> shift = nodeShift(kCellCentred);
    out.resize(particles, ncomp);
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& set = particles.set(l);
        const CubeGeometry g = geometryOf(m_grid, particles.cube(l));
        for (int c = 0; c < ncomp; ++c) {
            if (m_grid.dimension() == 2) {
                interpolateSet<2>(set, g, shift, field.view(l, c), out.values(l, c));
            } else {
                interpolateSet<3>(set, g, shift, field.view(l, c), out.values(l, c));
            }
        }
    }
}

long long ParticleTransfer::interpolateCellsMasked(const Field& field, const Field& mask,
                                                   const ParticleContainer& particles,
                                                   ParticleValues& out) const {
    out.resize(particles, field.numComponents());
    return interpolateCellsMasked(field, mask, particles,
                                  [&](int l, int c) { return out.values(l, c); });
}

long long ParticleTransfer::interpolateCellsMasked(
    const Field& field, const Field& mask, const ParticleContainer& particles,
    const std::function<std::span<Real>(int set, int comp)>& target) const {
    checkField(field, "interpolateCellsMasked", 1);
    checkField(mask, "interpolateCellsMasked", 1);
    checkParticles(particles, "interpolateCellsMasked");
    const int ncomp = field.numComponents();
    const auto blockStride = static_cast<std::ptrdiff_t>(field.layout().blockSize());
    std::vector<std::span<Real>> outs(static_cast<std::size_t>(ncomp));
    long long flagged = 0;
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& set = particles.set(l);
        const CubeGeometry g = geometryOf(m_grid, particles.cube(l));
        for (int c = 0; c < ncomp; ++c) {
            outs[static_cast<std::size_t>(c)] = target(l, c);
            if (outs[static_cast<std::size_t>(c)].size() != set.size()) {
                throw InternalError(
                    "ParticleTransfer::interpolateCellsMasked: a target does not match its set");
            }
        }
        const Real* origin = field.view(l, 0).origin;
        if (m_grid.dimension() == 2) {
            flagged +=
                interpolateMaskedSet<2>(set, g, origin, blockStride, ncomp, mask.view(l, 0), outs);
        } else {
            flagged +=
                interpolateMaskedSet<3>(set, g, origin, blockStride, ncomp, mask.view(l, 0), outs);
        }
    }
    return flagged;
}

void ParticleTransfer::deposit(int faceAxis, const ParticleContainer& particles,
                               const ParticleColumns* columns, Field& weight, Field* values,
                               BodySelection select) const {
    const char* what = faceAxis == kCellCentred ? "depositToCells" : "depositToFaces";
    if (faceAxis < kCellCentred || faceAxis >= m_grid.dimension()) {
        throw InternalError(std::string("ParticleTransfer::") + what + ": face axis out of range");
    }
    checkField(weight, what, 1);
    checkParticles(particles, what);
    const int ncomp = columns != nullptr ? columns->numComponents() : 0;
    if (values != nullptr) {
        checkField(*values, what, 1);
        if (values->numComponents() != ncomp || columns->numSets() != particles.numSets()) {
            throw InternalError(std::string("ParticleTransfer::") + what +
                                ": the value field and the particle columns disagree");
        }
    }
    weight.fill(0.0);
    if (values != nullptr) {
        values->fill(0.0);
    }
    const std::array<Real, 3> shift = nodeShift(faceAxis);
    const CubeLayout& layout = weight.layout();
    std::vector<const Real*> q(static_cast<std::size_t>(ncomp));
    std::vector<Real*> out(static_cast<std::size_t>(ncomp));
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& set = particles.set(l);
        for (int c = 0; c < ncomp; ++c) {
            const std::span<const Real> column = (*columns)(l, c);
            if (column.size() != set.size()) {
                throw InternalError(std::string("ParticleTransfer::") + what +
                                    ": a particle column does not match its set");
            }
            q[static_cast<std::size_t>(c)] = column.data();
            out[static_cast<std::size_t>(c)] = values->view(l, c).origin;
        }
        const CubeGeometry g = geometryOf(m_grid, particles.cube(l));
        Real* w = weight.view(l, 0).origin;
        if (m_grid.dimension() == 2) {
            depositSet<2>(set, g, shift, select, w, layout.sy(), layout.sz(), q, out);
        } else {
            depositSet<3>(set, g, shift, select, w, layout.sy(), layout.sz(), q, out);
        }
    }
}

void ParticleTransfer::depositToCells(const ParticleContainer& particles,
                                      const ParticleColumns& columns, Field& weight, Field& values,
                                      BodySelection select) const {
    deposit(kCellCentred, particles, &columns, weight, &values, select);
}

void ParticleTransfer::depositToCells(const ParticleContainer& particles, Field& weight,
                                      BodySelection select, CellKernel kernel) const {
    if (kernel == CellKernel::Tent) {
        deposit(kCellCentred, particles, nullptr, weight, nullptr, select);
        return;
    }
    checkField(weight, "depositToCells", 1);
    checkParticles(particles, "depositToCells");
    weight.fill(0.0);
    const CubeLayout& layout = weight.layout();
    for (int l = 0; l < particles.numSets(); ++l) {
        const CubeGeometry g = geometryOf(m_grid, particles.cube(l));
        Real* w = weight.view(l, 0).origin;
        if (m_grid.dimension() == 2) {
            depositQuadraticSet<2>(particles.set(l), g, select, w, layout.sy(), layout.sz());
        } else {
            depositQuadraticSet<3>(particles.set(l), g, select, w, layout.sy(), layout.sz());
        }
    }
}

void ParticleTransfer::depositToFaces(int axis, const ParticleContainer& particles,
                                      const ParticleColumns& columns, Field& weight, Field& values,
                                      BodySelection select) const {
    if (axis < 0) {
        throw InternalError("ParticleTransfer::depositToFaces: face axis out of range");
    }
    deposit(axis, particles, &columns, weight, &values, select);
}

void ParticleTransfer::depositToFaces(int axis, const ParticleContainer& particles, Field& weight,
                                      BodySelection select) const {
    if (axis < 0) {
        throw InternalError("ParticleTransfer::depositToFaces: face axis out of range");
    }
    deposit(axis, particles, nullptr, weight, nullptr, select);
}

void ParticleTransfer::foldWallGhosts(Field& field, int faceAxis) const {
    checkField(field, "foldWallGhosts", 1);
    if (faceAxis < kCellCentred || faceAxis >= m_grid.dimension()) {
        throw InternalError("ParticleTransfer::foldWallGhosts: face axis out of range");
    }
    const CubeLayout& layout = field.layout();
    const int n = layout.n;
    // Deposits reach ghost layer 1 only; deeper layers are folded too (when
    // the cube is deep enough to mirror them) so the routine is a pure mirror.
    const int layers = std::min(layout.ghost, n);
    forEachOwnedCube(m_grid, m_partition, [&](const OwnedCube& cube) {
        // Axis by axis, each over the full tangential extent: an edge ghost
        // beyond a wall first moves into the cube-face ghost next to it, which
        // accumulate then carries to the neighbour.
        for (int axis = 0; axis < layout.dim; ++axis) {
            if (axis == faceAxis) {
                continue; // the wall faces of the family are real faces
            }
            for (int side = 0; side < 2; ++side) {
                if (!cube.isBoundaryFace(2 * axis + side)) {
                    continue;
                }
                for (int m = 0; m < layers; ++m) {
                    const int ghost = side == 0 ? -1 - m : n + m;
                    const int mirror = side == 0 ? m : n - 1 - m;
                    for (int c = 0; c < field.numComponents(); ++c) {
                        const FieldView v = field.view(cube.local, c);
                        forPlane(layout, axis, ghost, true, [&](int i, int j, int k) {
                            int mi = i;
                            int mj = j;
                            int mk = k;
                            withIndex(mi, mj, mk, axis, mirror);
                            v(mi, mj, mk) += v(i, j, k);
                            v(i, j, k) = 0.0;
                        });
                    }
                }
            }
        }
    });
}

void ParticleTransfer::completeDeposits(HaloExchanger& halo,
                                        const std::vector<DepositFields>& deposits) {
    std::vector<Field*> fields;
    // Face deposits normal to a non-periodic axis, with their scratch fields.
    struct WallPlanes {
        const DepositFields* deposit;
        Field* scratch;
    };
    std::vector<WallPlanes> wallPlanes;
    std::size_t scratchUsed = 0;
    for (const DepositFields& d : deposits) {
        if (d.weight == nullptr) {
            throw InternalError(
                "ParticleTransfer::completeDeposits: a deposit without a weight field");
        }
        checkField(*d.weight, "completeDeposits", 1);
        foldWallGhosts(*d.weight, d.faceAxis);
        fields.push_back(d.weight);
        const int ncomp = d.values != nullptr ? d.values->numComponents() : 0;
        if (d.values != nullptr) {
            checkField(*d.values, "completeDeposits", 1);
            foldWallGhosts(*d.values, d.faceAxis);
            fields.push_back(d.values);
        }
        // A grid property, the same on every rank, so every rank sends the
        // same fields and the accumulate messages match.
        if (d.faceAxis == kCellCentred || m_grid.periodic(d.faceAxis)) {
            continue;
        }
        const CubeLayout& layout = d.weight->layout();
        if (scratchUsed == m_scratch.size()) {
            m_scratch.push_back(nullptr);
        }
        std::unique_ptr<Field>& scratch = m_scratch[scratchUsed++];
        if (!scratch || !(scratch->layout() == layout) ||
            scratch->numCubes() != d.weight->numCubes() || scratch->numComponents() != 1 + ncomp) {
            scratch = std::make_unique<Field>("transfer_wall_faces", layout, d.weight->numCubes(),
                                              1 + ncomp);
        } else {
            scratch->fill(0.0);
        }
        // The wall plane (index N along the axis) moves to the scratch's last
        // interior plane N - 1, where accumulate sums its tangential ghosts
        // into the neighbouring wall cubes like any interior plane; nothing
        // else of the scratch is non-zero, so nothing else lands there.
        const int n = layout.n;
        const int axis = d.faceAxis;
        forEachOwnedCube(m_grid, m_partition, [&](const OwnedCube& cube) {
            if (!cube.isBoundaryFace(2 * axis + 1)) {
                return;
            }
            for (int c = 0; c <= ncomp; ++c) {
                const FieldView from =
                    c == 0 ? d.weight->view(cube.local, 0) : d.values->view(cube.local, c - 1);
                const FieldView to = scratch->view(cube.local, c);
                forPlane(layout, axis, n, true, [&](int i, int j, int k) {
                    int ti = i;
                    int tj = j;
                    int tk = k;
                    withIndex(ti, tj, tk, axis, n - 1);
                    to(ti, tj, tk) = from(i, j, k);
                    from(i, j, k) = 0.0;
                });
            }
        });
        fields.push_back(scratch.get());
        wallPlanes.push_back(WallPlanes{&d, scratch.get()});
    }
    halo.accumulate(fields);
    for (const WallPlanes& w : wallPlanes) {
        const DepositFields& d = *w.deposit;
        const CubeLayout& layout = d.weight->layout();
        const int n = layout.n;
        const int axis = d.faceAxis;
        const int ncomp = d.values != nullptr ? d.values->numComponents() : 0;
        forEachOwnedCube(m_grid, m_partition, [&](const OwnedCube& cube) {
            if (!cube.isBoundaryFace(2 * axis + 1)) {
                return;
            }
            for (int c = 0; c <= ncomp; ++c) {
                const FieldView to =
                    c == 0 ? d.weight->view(cube.local, 0) : d.values->view(cube.local, c - 1);
                const ConstFieldView from = w.scratch->cview(cube.local, c);
                // Tangential interior only: the owned wall faces.
                forPlane(layout, axis, n, false, [&](int i, int j, int k) {
                    int fi = i;
                    int fj = j;
                    int fk = k;
                    withIndex(fi, fj, fk, axis, n - 1);
                    to(i, j, k) = from(fi, fj, fk);
                });
            }
        });
    }
}

} // namespace cubefsi
