// BoundaryFill: ghost cells beyond non-periodic domain faces, for cell-centred
// vectors (ncomp = dimension) and scalars. Call after HaloExchanger::exchange:
// faces are filled in the order x, y, z over the full tangential extent,
// ghosts included, so edges and corners between a wall and a neighbour (or two
// walls) come out consistent. Local (no communication).
//
// Mirror rules, ghost layer m beyond a face taking interior layer m inside it:
//   wall, inflow  u_g = 2 u_b - u_m   (Dirichlet: the face value is u_b)
//   slip          normal component odd (u_n = 0 at the face), tangential even
//   outflow       u_g = u_m           (zero normal gradient)
//   scalar, zero-gradient kind: even everywhere;
//   scalar, pressure kind: even at wall/slip/inflow, odd (p = 0) at outflow;
//   scalar, velocity-component kind a (the homogeneous rule of component a,
//   for corrections of a velocity solve): odd at wall and inflow faces and at
//   slip faces normal to a, even at outflow faces and slip faces along a.
// A wall or inflow face may instead carry a velocity profile u_b(x, t),
// evaluated at the face centre of every boundary cell (tangential ghosts
// included) at the time given by setTime().
#pragma once

#include "core/base/Types.hpp"
#include "cube/CubeGrid.hpp"
#include "cube/FaceType.hpp"
#include "cube/Field.hpp"
#include "cube/Partition.hpp"

#include <array>
#include <functional>

namespace cubefsi {

struct FaceBoundary {
    FaceType type = FaceType::Wall;
    Vec3 velocity = Vec3::Zero(); // wall or inflow velocity
};

// Zero sets the ghosts beyond walls to 0 (masks: nothing valid outside).
// VelocityX/Y/Z: the homogeneous rule of one velocity component (see above).
enum class ScalarBoundary { ZeroGradient, Pressure, Zero, VelocityX, VelocityY, VelocityZ };

// The velocity-component kind of component a (0, 1, 2).
ScalarBoundary velocityComponentBoundary(int a);
// True when a scalar of this kind is fixed (odd ghost mirror, homogeneous
// Dirichlet) on a non-periodic face of this type normal to `faceAxis`;
// false: zero normal gradient (even mirror). Zero is neither (ghosts 0).
bool scalarFaceIsDirichlet(ScalarBoundary kind, FaceType type, int faceAxis);

using VelocityProfile = std::function<Vec3(const Vec3& x, double t)>;

class BoundaryFill {
public:
    BoundaryFill(const CubeGrid& grid, const Partition& partition,
                 const std::array<FaceBoundary, kNumFaces>& faces);

    // Time-dependent walls (e.g. an oscillating plate) update their velocity here.
    void setVelocity(int face, const Vec3& velocity);
    // Space- and time-dependent Dirichlet velocity on a wall or inflow face.
    void setProfile(int face, VelocityProfile profile);
    // The time at which profiles are evaluated.
    void setTime(double t) { m_time = t; }
    double time() const { return m_time; }
    const FaceBoundary& face(int f) const { return m_faces[static_cast<std::size_t>(f)]; }

    // Fill `layers` ghost layers (default: all of the field's ghosts).
    void fillVector(Field& u, int layers = -1) const;
    // The same for face-normal velocities (component a on the low faces of
    // family a, as SimulationState::faceVelocity): the tangential ghosts of
    // each component follow the vector rules; component a is left alone along
    // its own axis a, where the boundary face itself (index 0 or N) is a real,
    // computed value and no further ghost is needed.
    void fillFaceVector(Field& uf, int layers = -1) const;
    void fillScalar(Field& s, ScalarBoundary kind, int layers = -1) const;

private:
    // sign[c] and value[c]: ghost = sign * interior + value, per component.
    // skipComponent: a component not to touch (-1: none).
    void fill(Field& f, int face, int layers, const Real* sign, const Real* value,
              int skipComponent = -1) const;
    // faceCentred: component c sits on the low faces of family c.
    void fillProfile(Field& u, int face, int layers, bool faceCentred = false) const;
    void fillVectorRules(Field& u, int layers, bool faceCentred) const;

    const CubeGrid& m_grid;
    const Partition& m_partition;
    std::array<FaceBoundary, kNumFaces> m_faces;
    std::array<VelocityProfile, kNumFaces> m_profiles;
    double m_time = 0.0;
};

} // namespace cubefsi
