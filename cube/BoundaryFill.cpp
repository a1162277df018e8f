#include "cube/BoundaryFill.hpp"

#include "core/base/Error.hpp"
#include "cube/CellLoops.hpp"

#include <algorithm>
#include <vector>

namespace cubefsi {

ScalarBoundary velocityComponentBoundary(int a) {
    static constexpr ScalarBoundary kinds[3] = {
        ScalarBoundary::VelocityX, ScalarBoundary::VelocityY, ScalarBoundary::VelocityZ};
    if (a < 0 || a > 2) {
        throw InternalError("velocityComponentBoundary: component out of range");
    }
    return kinds[a];
}

bool scalarFaceIsDirichlet(ScalarBoundary kind, FaceType type, int faceAxis) {
    switch (kind) {
    case ScalarBoundary::ZeroGradient:
    case ScalarBoundary::Zero:
        return false;
    case ScalarBoundary::Pressure:
        return type == FaceType::Outflow;
    case ScalarBoundary::VelocityX:
    case ScalarBoundary::VelocityY:
    case ScalarBoundary::VelocityZ: {
        const int component = static_cast<int>(kind) - static_cast<int>(ScalarBoundary::VelocityX);
        return type == FaceType::Wall || type == FaceType::Inflow ||
               (type == FaceType::Slip && component == faceAxis);
    }
    }
    return false;
}

BoundaryFill::BoundaryFill(const CubeGrid& grid, const Partition& partition,
                           const std::array<FaceBoundary, kNumFaces>& faces)
    : m_grid(grid), m_partition(partition), m_faces(faces) {
    for (int a = 0; a < grid.dimension(); ++a) {
        const bool lo = faces[static_cast<std::size_t>(2 * a)].type == FaceType::Periodic;
        const bool hi = faces[static_cast<std::size_t>(2 * a + 1)].type == FaceType::Periodic;
        if (lo != grid.periodic(a) || hi != grid.periodic(a)) {
            throw InternalError("BoundaryFill: periodic faces disagree with the grid");
        }
    }
}

void BoundaryFill::setVelocity(int face, const Vec3& velocity) {
    m_faces[static_cast<std::size_t>(face)].velocity = velocity;
}

void BoundaryFill::setProfile(int face, VelocityProfile profile) {
    const FaceType t = m_faces[static_cast<std::size_t>(face)].type;
    if (t != FaceType::Wall && t != FaceType::Inflow) {
        throw InternalError(
            "BoundaryFill::setProfile: only wall and inflow faces take a velocity profile");
    }
    m_profiles[static_cast<std::size_t>(face)] = std::move(profile);
}

void BoundaryFill::fillProfile(Field& u, int face, int layers, bool faceCentred) const {
    const CubeLayout& L = u.layout();
    const int axis = faceAxis(face);
    const int n = L.n;
    const int g = L.ghost;
    const Real h = m_grid.dx();
    const VelocityProfile& profile = m_profiles[static_cast<std::size_t>(face)];
    int lo[3] = {-g, -g, -L.gz()};
    int hi[3] = {n + g, n + g, L.nz() + L.gz()};
    lo[axis] = 0;
    hi[axis] = 1;
    forEachOwnedCube(m_grid, m_partition, [&](const OwnedCube& cube) {
        if (!cube.isBoundaryFace(face)) {
            return;
        }
        const int local = cube.local;
        const Vec3 origin = cube.lo;
        FieldView v[3];
        for (int c = 0; c < L.dim; ++c) {
            v[c] = u.view(local, c);
        }
        forEachCellInBox(lo, hi, [&](int i, int j, int k) {
            int idx[3] = {i, j, k};
            Vec3 x = origin;
            for (int a = 0; a < L.dim; ++a) {
                x[a] += a == axis ? (faceSide(face) == 0 ? 0.0 : n * h) : (idx[a] + 0.5) * h;
            }
            for (int c = 0; c < L.dim; ++c) {
                if (faceCentred && c == axis) {
                    continue; // the boundary face itself is a computed value
                }
                Vec3 xc = x;
                if (faceCentred) {
                    xc[c] -= 0.5 * h; // component c lives on the low face of family c
                }
                const Real ub = profile(xc, m_time)[c];
                for (int m = 0; m < layers; ++m) {
                    int gi[3] = {i, j, k};
                    int ii[3] = {i, j, k};
                    gi[axis] = faceSide(face) == 0 ? -1 - m : n + m;
                    ii[axis] = faceSide(face) == 0 ? m : n - 1 - m;
                    v[c](gi[0], gi[1], gi[2]) = 2.0 * ub - v[c](ii[0], ii[1], ii[2]);
                }
            }
        });
    });
}

void BoundaryFill::fill(Field& f, int face, int layers, const Real* sign, const Real* value,
                        int skipComponent) const {
    const CubeLayout& L = f.layout();
    const int axis = faceAxis(face);
    const int n = L.n;
    const int g = L.ghost;
    // Tangential ranges cover the ghosts too; the normal index is handled below.
    int a0[3] = {-g, -g, -L.gz()};
    int a1[3] = {n + g, n + g, L.nz() + L.gz()};
    a0[axis] = 0;
    a1[axis] = 1;
    const std::ptrdiff_t stride[3] = {1, L.sy(), L.sz()};
    forEachOwnedCube(m_grid, m_partition, [&](const OwnedCube& cube) {
        if (!cube.isBoundaryFace(face)) {
            return;
        }
        const int local = cube.local;
        for (int c = 0; c < f.numComponents(); ++c) {
            if (c == skipComponent) {
                continue;
            }
            const FieldView v = f.view(local, c);
            const Real s = sign[c];
            const Real b = value[c];
            for (int m = 0; m < layers; ++m) {
                // ghost index and its mirror image along the normal axis
                const int ghost = faceSide(face) == 0 ? -1 - m : n + m;
                const int inner = faceSide(face) == 0 ? m : n - 1 - m;
                // The planes of the ghosts and of their mirror images, walked
                // with the normal index pinned to 0 (a0/a1 above).
                const Real* in = v.origin + inner * stride[axis];
                Real* out = v.origin + ghost * stride[axis];
                for (int k = a0[2]; k < a1[2]; ++k) {
                    for (int j = a0[1]; j < a1[1]; ++j) {
                        const std::ptrdiff_t row = j * stride[1] + k * stride[2];
                        for (int i = a0[0]; i < a1[0]; ++i) {
                            out[row + i] = s * in[row + i] + b;
                        }
                    }
                }
            }
        }
    });
}

void BoundaryFill::fillVector(Field& u, int layers) const {
    fillVectorRules(u, layers, false);
}

void BoundaryFill::fillFaceVector(Field& uf, int layers) const {
    fillVectorRules(uf, layers, true);
}

void BoundaryFill::fillVectorRules(Field& u, int layers, bool faceCentred) const {
    const int dim = m_grid.dimension();
    if (u.numComponents() != dim) {
        throw InternalError("BoundaryFill::fillVector: field '" + u.name() + "' is not a vector");
    }
    if (layers < 0) {
        layers = u.layout().ghost;
    }
    for (int face = 0; face < 2 * dim; ++face) {
        const FaceBoundary& fb = m_faces[static_cast<std::size_t>(face)];
        Real sign[3] = {1.0, 1.0, 1.0};
        Real value[3] = {0.0, 0.0, 0.0};
        switch (fb.type) {
        case FaceType::Periodic:
            continue;
        case FaceType::Wall:
        case FaceType::Inflow:
            if (m_profiles[static_cast<std::size_t>(face)]) {
                fillProfile(u, face, layers, faceCentred);
                continue;
            }
            for (int c = 0; c < dim; ++c) {
                sign[c] = -1.0;
                value[c] = 2.0 * fb.velocity[c];
            }
            break;
        case FaceType::Slip:
            sign[faceAxis(face)] = -1.0;
            break;
        case FaceType::Outflow:
            break;
        }
        fill(u, face, layers, sign, value, faceCentred ? faceAxis(face) : -1);
    }
}

void BoundaryFill::fillScalar(Field& s, ScalarBoundary kind, int layers) const {
    if (layers < 0) {
        layers = s.layout().ghost;
    }
    const int dim = m_grid.dimension();
    std::vector<Real> sign(static_cast<std::size_t>(s.numComponents()), 1.0);
    const std::vector<Real> value(sign.size(), 0.0);
    for (int face = 0; face < 2 * dim; ++face) {
        const FaceType type = m_faces[static_cast<std::size_t>(face)].type;
        if (type == FaceType::Periodic) {
            continue;
        }
        const bool dirichlet = scalarFaceIsDirichlet(kind, type, faceAxis(face));
        std::fill(sign.begin(), sign.end(),
                  kind == ScalarBoundary::Zero ? 0.0
                  : dirichlet                  ? -1.0
                                               : 1.0);
        fill(s, face, layers, sign.data(), value.data());
    }
}

} // namespace cubefsi
