// BoundaryFill: the mirror rules put the wall value on the face (Dirichlet),
// zero normal velocity at slip faces, and zero gradient for scalars; corners
// between walls and between a wall and a neighbour are consistent.
#include "core/base/Comm.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/HaloExchanger.hpp"
#include "cube/Partition.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace cubefsi;

namespace {

// A smooth function of the global cell centre, per component.
Real smooth(const Vec3& x, int c) {
    return std::sin(1.3 * x[0] + 0.7 * c) + std::cos(0.9 * x[1]) * (1.0 + 0.2 * x[2]);
}

struct Setup {
    CubeGrid grid;
    Partition part;
    CubeLayout layout;
};

void fillSmooth(const Setup& s, Field& f) {
    const Real dx = s.grid.dx();
    for (int cube : s.part.myCubes()) {
        const Vec3 lo = s.grid.cubeLo(cube);
        for (int c = 0; c < f.numComponents(); ++c) {
            const FieldView v = f.view(s.part.localIndex(cube), c);
            for (int k = 0; k < s.layout.nz(); ++k) {
                for (int j = 0; j < s.layout.n; ++j) {
                    for (int i = 0; i < s.layout.n; ++i) {
                        const Vec3 x =
                            lo + dx * Vec3(i + 0.5, j + 0.5, s.layout.dim == 3 ? k + 0.5 : 0.0);
                        v(i, j, k) = smooth(x, c);
                    }
                }
            }
        }
    }
}

} // namespace

TEST_CASE("BoundaryFill: face values of walls, slip, inflow, outflow in 3D", "[cube][mpi]") {
    const Comm comm;
    const CubeGrid grid(3, Int3{2, 2, 2}, 4, Vec3::Zero(), 0.125, {false, false, false});
    const Setup s{grid, Partition::build(grid, comm), CubeLayout{3, 4, 2}};
    std::array<FaceBoundary, kNumFaces> faces{};
    faces[0] = {FaceType::Inflow, Vec3(1.5, 0.0, 0.0)};
    faces[1] = {FaceType::Outflow, Vec3::Zero()};
    faces[2] = {FaceType::Slip, Vec3::Zero()};
    faces[3] = {FaceType::Wall, Vec3(0.0, 0.0, 0.0)};
    faces[4] = {FaceType::Wall, Vec3(0.0, 0.0, 0.0)};
    faces[5] = {FaceType::Wall, Vec3(1.0, -0.5, 0.0)}; // moving lid
    const BoundaryFill fill(grid, s.part, faces);
    Field u("u", s.layout, s.part.numMyCubes(), 3);
    Field p("p", s.layout, s.part.numMyCubes(), 1);
    fillSmooth(s, u);
    fillSmooth(s, p);
    HaloExchanger halo(grid, s.part, comm, s.layout, 2);
    halo.exchange({&u, &p});
    fill.fillVector(u);
    fill.fillScalar(p, ScalarBoundary::Pressure);

    long long bad = 0;
    long long checked = 0;
    const int n = 4;
    auto expectNear = [&](Real got, Real want) {
        bad += std::abs(got - want) > 1e-13 ? 1 : 0;
        ++checked;
    };
    for (int cube : s.part.myCubes()) {
        const int local = s.part.localIndex(cube);
        for (int face = 0; face < 6; ++face) {
            if (!grid.isBoundaryFace(cube, face)) {
                continue;
            }
            const int axis = face / 2;
            const bool high = face % 2 == 1;
            // Tangential range: the whole ghost-extended face (corners included).
            for (int t1 = -2; t1 < n + 2; ++t1) {
                for (int t2 = -2; t2 < n + 2; ++t2) {
                    for (int m = 0; m < 2; ++m) {
                        int g[3];
                        int in[3];
                        const int ta = (axis + 1) % 3;
                        const int tb = (axis + 2) % 3;
                        g[ta] = in[ta] = t1;
                        g[tb] = in[tb] = t2;
                        g[axis] = high ? n + m : -1 - m;
                        in[axis] = high ? n - 1 - m : m;
                        // Only where the tangential cell is valid after the faces
                        // filled before this one (lower axes) or by the exchange.
                        bool known = true;
                        for (int b : {ta, tb}) {
                            const int idx = g[b];
                            if (idx < 0 || idx >= n) {
                                Offset o{{0, 0, 0}};
                                o.d[b] = idx < 0 ? -1 : 1;
                                if (grid.neighbour(cube, o) < 0 && b > axis) {
                                    known = false; // filled later, by the face of axis b
                                }
                            }
                        }
                        if (!known) {
                            continue;
                        }
                        const FaceType type = faces[static_cast<std::size_t>(face)].type;
                        for (int c = 0; c < 3; ++c) {
                            const ConstFieldView v = u.cview(local, c);
                            const Real gv = v(g[0], g[1], g[2]);
                            const Real iv = v(in[0], in[1], in[2]);
                            const Real wall = faces[static_cast<std::size_t>(face)].velocity[c];
                            if (type == FaceType::Wall || type == FaceType::Inflow) {
                                expectNear(0.5 * (gv + iv), wall);
                            } else if (type == FaceType::Slip) {
                                expectNear(c == axis ? gv + iv : gv - iv, 0.0);
                            } else {
                                expectNear(gv, iv);
                            }
                        }
                        const ConstFieldView pv = p.cview(local);
                        if (type == FaceType::Outflow) {
                            expectNear(pv(g[0], g[1], g[2]) + pv(in[0], in[1], in[2]),
                                       0.0); // p = 0
                        } else {
                            expectNear(pv(g[0], g[1], g[2]), pv(in[0], in[1], in[2])); // dp/dn = 0
                        }
                    }
                }
            }
        }
    }
    CHECK(comm.sum(bad) == 0);
    // 6 faces of 4 cubes each, 8x8 extended face cells, 2 layers, 4 values, minus skipped corners
    CHECK(comm.sum(checked) > 6 * 4 * 4 * 4 * 2 * 4);
}

TEST_CASE("BoundaryFill: 2D lid cavity corners and zero-gradient scalars", "[cube][mpi]") {
    const Comm comm;
    const CubeGrid grid(2, Int3{2, 2, 1}, 8, Vec3::Zero(), 1.0 / 16, {false, false, false});
    const Setup s{grid, Partition::build(grid, comm), CubeLayout{2, 8, 2}};
    std::array<FaceBoundary, kNumFaces> faces{};
    faces[3] = {FaceType::Wall, Vec3(1.0, 0.0, 0.0)};
    const BoundaryFill fill(grid, s.part, faces);
    Field u("u", s.layout, s.part.numMyCubes(), 2);
    Field phi("phi", s.layout, s.part.numMyCubes(), 1);
    fillSmooth(s, u);
    fillSmooth(s, phi);
    HaloExchanger halo(grid, s.part, comm, s.layout, 2);
    halo.exchange({&u, &phi});
    fill.fillVector(u);
    fill.fillScalar(phi, ScalarBoundary::ZeroGradient);
    long long bad = 0;
    for (int cube : s.part.myCubes()) {
        const int local = s.part.localIndex(cube);
        const Int3 c = grid.lattice(cube);
        const ConstFieldView ux = u.cview(local, 0);
        const ConstFieldView f = phi.cview(local);
        if (c[1] == 1) {
            // Lid: the face average is the lid speed along the whole top,
            // including the ghost columns at the side walls (corners).
            for (int i = -2; i < 10; ++i) {
                bad += std::abs(0.5 * (ux(i, 8) + ux(i, 7)) - 1.0) > 1e-13 ? 1 : 0;
                bad += f(i, 9) != f(i, 6) ? 1 : 0;
            }
        }
        if (c[0] == 0 && c[1] == 0) {
            // Bottom-left corner ghost: mirror of the x-ghost across y, i.e.
            // (-1,-1) = -(-u(0,0)) = u(0,0) for no-slip walls.
            bad += std::abs(ux(-1, -1) - ux(0, 0)) > 1e-13 ? 1 : 0;
            bad += f(-2, -1) != f(1, 0) ? 1 : 0;
        }
    }
    CHECK(comm.sum(bad) == 0);
}
