// Transfer: marker particles <-> cube mesh. Interpolation of cell and face
// fields to the particles, and deposition of particle quantities to cells and
// faces, all with the same tent weights (bilinear in 2D, trilinear in 3D,
// support one cell each side of a node).
//
// Geometry. For a particle at x in cube c, s = (x - cubeLo(c)) / h, clamped to
// [0, N] per axis (a set's particles lie in their cube; the clamp absorbs
// round-off). Cell (i, j, k) is centred at s = (i + 1/2, j + 1/2, k + 1/2).
// Faces of family a (normal to axis a) follow SimulationState: the value at
// cell index (i, j, k) belongs to that cell's LOW face, at s_a = i and at the
// cell centre in the other axes. Weight of a node = product over the axes of
// max(0, 1 - |s - node|).
//
// Stencils never leave ghost layer 1: a cell stencil uses indices [-1, N] per
// axis; a face stencil of family a uses [0, N] along a (a particle exactly on
// the cube's high face takes faces N - 1 and N) and [-1, N] across.
//
// Interpolation (local, no MPI) READS ghost layer 1 of its input fields, which
// must be valid there: after HaloExchanger::exchange and the boundary fill,
// including the ghosts beyond walls (the fill's values are used as they are).
// For faceVelocity that includes face N along each component's own axis.
// Constants are reproduced bitwise (lerp form), linear fields to round-off.
//
// Deposition is two steps:
//  1. depositToCells / depositToFaces (local): ZERO the target fields, ghosts
//     included, then add V_p w and V_p w q_p of every particle into the
//     interior and ghost layer 1 of its cube.
//  2. completeDeposits (collective over the exchanger's communicator): folds
//     the deposits beyond non-periodic walls back into the domain (mirror:
//     ghost cell -1-m -> interior cell m, N+m -> N-1-m; axes in the order
//     x, y, z, each over the full tangential extent, ghosts included, so an
//     edge or corner ghost beyond a wall and across a cube face first moves to
//     the cube-face ghost and then travels with it), then sums every ghost
//     into its owner with HaloExchanger::accumulate (one call, one message per
//     peer, partition-independent order). The fold MUST precede accumulate:
//     accumulate ignores ghosts beyond walls, and after it the cube-face
//     ghosts a fold would move into are gone. foldWallGhosts() is the local
//     fold alone, for callers that run their own accumulate.
// After completion every ghost of a deposited field is zero (except the high
// wall faces, below); sums over the owned entries equal the particle sums up
// to round-off (exactly conservative: the fold moves, it never drops).
//
// Face ownership. A face on a cube boundary is both face N of the low cube
// (ghost layer 1, index N) and face 0 of the high cube (interior index 0). Its
// owner is the HIGH cube, as its own low face 0; accumulate carries the low
// cube's index-N deposit there, since index N along a is the ghost that
// mirrors the next cube's index 0. The owned faces of family a in a cube are
// indices [0, N) along a, interior across; EXCEPT on a non-periodic high wall
// along a, where no high cube exists: face N of the last cube (index N, ghost
// layer 1) is the wall face and that cube owns it. Its tangential ghost
// deposits (a particle near a cube edge on the wall) are summed into the
// neighbouring wall cubes through a scratch field in the same accumulate call,
// so wall faces are conserved too. Faces on walls have half a control volume
// in the domain: a fully covered wall face gets weight V_cell / 2 (no fold
// along a face family's own normal; weights on faces sum to sum V_p). Divide
// by V_cell / 2 there when forming phi_f. Fill face N of the other cubes from
// the owners with HaloExchanger::exchange if a kernel needs both faces of
// every cell.
//
// Typical use (solid model): weight = phi_c V_cell; values / weight = X_c
// (reference map), x_bar_c (mean position), stress; per body or group of bodies
// with a BodySelection.
#pragma once

#include "core/base/Types.hpp"
#include "cube/CubeGrid.hpp"
#include "cube/Field.hpp"
#include "cube/HaloExchanger.hpp"
#include "cube/Partition.hpp"
#include "particles/ParticleContainer.hpp"

#include <cstddef>
#include <functional>
#include <memory>
#include <span>
#include <vector>

namespace cubefsi {

// Deposit target kind: cell-centred (as opposed to a face family 0..2).
constexpr int kCellCentred = -1;
// Deposit every particle, whatever its body.
constexpr int kAllBodies = -1;

// The particles a deposit takes: every one (kAllBodies), one body's, or those
// of the bodies of one group (groupOfBody[b] == group, as BodyGroups forms).
struct BodySelection {
    BodySelection(int body = kAllBodies) : id(body) {} // implicit: a body index or kAllBodies
    BodySelection(std::span<const int> groupOfBody, int group) : id(group), groupOf(groupOfBody) {}
    bool takes(int body) const {
        return id == kAllBodies ||
               (groupOf.empty() ? body : groupOf[static_cast<std::size_t>(body)]) == id;
    }
    int id;
    std::span<const int> groupOf;
};

// Weights of a cell-centred weight-only deposit. The tent is the kernel of
// every other transfer; the quadratic B-spline (3 cells per axis) is for the
// volume fraction: on a stretched particle lattice the tent's phi ripples
// and its loss of clipped area are several times the B-spline's
// (docs/method.md, volume fraction).
enum class CellKernel { Tent, QuadraticBSpline };

// Per-particle results for every set of a container: numComponents arrays per
// set, each as long as the set (SoA like ParticleSet, so that an update is a
// plain loop: x(a)[p] += dt * (1.5 * v.values(l, a)[p] - 0.5 * vPrev(a)[p])).
// Indices follow the container at the time of resize(); they are invalid after
// the sets change (migration, compact, sortById).
class ParticleValues {
public:
    // Sizes the arrays for `particles` (capacity is kept across calls).
    // Contents are unspecified until a kernel writes them.
    void resize(const ParticleContainer& particles, int numComponents);

    int numSets() const { return static_cast<int>(m_sizes.size()); }
    int numComponents() const { return m_numComponents; }
    std::size_t size(int set) const { return m_sizes[static_cast<std::size_t>(set)]; }
    std::span<Real> values(int set, int comp);
    std::span<const Real> values(int set, int comp) const;

private:
    int m_numComponents = 0;
    std::vector<std::size_t> m_sizes;
    std::vector<std::vector<Real>> m_data; // per set: component-major, size * ncomp
};

// The quantities a deposit spreads: for every set of one container and every
// component, a read-only span as long as the set. Non-owning: it points into
// the ParticleSets (or a ParticleValues), which must outlive it and keep their
// sizes. Components are appended in call order, e.g.
//   ParticleColumns q(particles); q.addReferenceMap(dim); q.addPositions(dim);
// gives X in components 0..dim-1 and x in dim..2dim-1.
class ParticleColumns {
public:
    explicit ParticleColumns(const ParticleContainer& particles);

    int numSets() const { return m_numSets; }
    int numComponents() const { return m_numComponents; }
    std::span<const Real> operator()(int set, int comp) const {
        return m_spans[static_cast<std::size_t>(comp) * static_cast<std::size_t>(m_numSets) +
                       static_cast<std::size_t>(set)];
    }

    // Each appends `count` components (axes / stress indices 0..count-1).
    void addPositions(int count);
    void addReferenceMap(int count);
    void addStress(int component); // one StressComponent
    // Component `comp` of per-particle results of the same container.
    void addValues(const ParticleValues& values, int comp);

private:
    template <class Get> void addComponent(Get&& get);

    const ParticleContainer* m_particles;
    int m_numSets;
    int m_numComponents = 0;
    std::vector<std::span<const Real>> m_spans; // [comp * numSets + set]
};

// What one deposit wrote, for completeDeposits(): a weight field (1
// component), an optional value field, and the kind (kCellCentred or the face
// family's axis).
struct DepositFields {
    Field* weight = nullptr;
    Field* values = nullptr; // may be null
    int faceAxis = kCellCentred;
};

// Kernels for one (grid, partition); both must outlive it. Fields must have
// the grid's dimension and N, ghost width >= 1, one block per owned cube; the
// container must match the partition. Violations throw InternalError.
class ParticleTransfer {
public:
    ParticleTransfer(const CubeGrid& grid, const Partition& partition);

    // --- Interpolation: local; reads ghost layer 1 (must be valid). ---

    // Particle velocity from the face-normal velocities (docs/method.md):
    // component a from faceVelocity component a at the family-a faces.
    // out gets dimension components.
    void interpolateFaceVelocity(const Field& faceVelocity, const ParticleContainer& particles,
                                 ParticleValues& out) const;
    // The same with each face's weight scaled by psi + kSolidFaceFloor, psi
    // the face's solid fraction (mean of its two cells' clipped phi; ghost
    // layer 1 valid, same layout as faceVelocity): a particle at a body's
    // surface takes the velocity of the solid side of its stencil
    // (particle_velocity: solid_face, docs/method.md). The floor keeps a
    // stencil without solid a plain interpolation.
    static constexpr Real kSolidFaceFloor = 1e-3;
    void interpolateFaceVelocitySolidWeighted(const Field& faceVelocity, const Field& solidFraction,
                                              const ParticleContainer& particles,
                                              ParticleValues& out) const;
    // Every component of a cell-centred field from the cell centres (the
    // paper's velocity interpolation when field = cell velocity). out gets
    // field.numComponents() components.
    void interpolateCells(const Field& field, const ParticleContainer& particles,
                          ParticleValues& out) const;
    // As interpolateCells, but only cells whose mask (1 component) is > 1/2
    // take part, with the weights renormalised over them; written as
    // v_ref + sum w (v - v_ref) / sum w so constants are reproduced bitwise.
    // Cells of zero weight do not count as being in the stencil. A particle
    // with no valid cell of positive weight gets 0 in every component; the
    // return value is the number of such particles on this rank.
    long long interpolateCellsMasked(const Field& field, const Field& mask,
                                     const ParticleContainer& particles, ParticleValues& out) const;
    // The same into arrays the caller names: component c of set l goes to
    // target(l, c), a span as long as the set (e.g. a ParticleSet work array,
    // so no per-particle copy is held twice).
    long long
    interpolateCellsMasked(const Field& field, const Field& mask,
                           const ParticleContainer& particles,
                           const std::function<std::span<Real>(int set, int comp)>& target) const;

    // --- Deposition, step 1: local; zeroes the targets, writes interior and
    //     ghost layer 1 (see the header paragraph). ---

    // weight = sum_p w V_p, values(c) = sum_p w V_p q_p(c); values must have
    // columns.numComponents() components. Only the particles `select` takes.
    void depositToCells(const ParticleContainer& particles, const ParticleColumns& columns,
                        Field& weight, Field& values, BodySelection select = kAllBodies) const;
    void depositToCells(const ParticleContainer& particles, Field& weight,
                        BodySelection select = kAllBodies,
                        CellKernel kernel = CellKernel::Tent) const;
    // The same at the faces normal to `axis` (< dimension), nodes at the face
    // positions of that family.
    void depositToFaces(int axis, const ParticleContainer& particles,
                        const ParticleColumns& columns, Field& weight, Field& values,
                        BodySelection select = kAllBodies) const;
    void depositToFaces(int axis, const ParticleContainer& particles, Field& weight,
                        BodySelection select = kAllBodies) const;

    // Local: moves every ghost value beyond a non-periodic face into its
    // mirror cell inside (ghost layer m -> interior layer m) and zeroes the
    // ghost; for a face family (faceAxis >= 0) only across its normal (the
    // wall faces along the normal are real faces, see the header paragraph).
    void foldWallGhosts(Field& field, int faceAxis = kCellCentred) const;

    // --- Deposition, step 2: collective over halo's communicator. ---
    // Fold, high-wall face handling and ONE accumulate for all the fields.
    // Every rank must pass the same list shape (kinds, component counts).
    // halo must be built for this grid and partition and the fields' layout.
    void completeDeposits(HaloExchanger& halo, const std::vector<DepositFields>& deposits);
    void completeDeposit(HaloExchanger& halo, const DepositFields& deposit) {
        completeDeposits(halo, std::vector<DepositFields>{deposit});
    }

private:
    void checkField(const Field& field, const char* what, int minComponents) const;
    void checkParticles(const ParticleContainer& particles, const char* what) const;
    void deposit(int faceAxis, const ParticleContainer& particles, const ParticleColumns* columns,
                 Field& weight, Field* values, BodySelection select) const;

    const CubeGrid& m_grid;
    const Partition& m_partition;
    // Scratch for the high-wall face planes, one per face deposit of a
    // completeDeposits() call, reused across calls.
    std::vector<std::unique_ptr<Field>> m_scratch;
};

} // namespace cubefsi
