// BodyContact: the gaps between the bodies and to the walls, and the
// short-range repulsion that keeps them apart (key contact; docs/method.md,
// "Contact").
//
// Only particles that are part of a body's continuum count: those where the
// solid fraction (all bodies, interpolated to the particle) is at least
// kAttachedFraction. A particle left behind by its body (a marker the
// interface flow carried off, alone in fluid cells) does not touch, and so
// cannot hold its body up from afar; the gaps are those of the continuum.
//
// Walls: every particle on its own rank, the forces summed exactly; with
// contact.walls: cells the wall forces come from the mesh instead
// (CellWallContact, added by the caller) and the particles give only the
// gaps. Pairs
// of bodies (several bodies only): the bodies' boundary particles
// (ReferenceBoundary, within 2h of the reference boundary), gathered to every
// rank in id order, so every rank evaluates the same pairs in the same
// order. Either way the result does not depend on the partition. The surface of a body lies half a
// particle spacing s outside its outermost particles, so the gap of a particle pair of bodies a and
// b is |x_p - x_q| - (s_a + s_b) / 2, and that of a particle and a wall its distance to the wall
// minus s_a / 2 (Wall and Slip faces; periodic axes use the nearest image).
//
// Force: a pair closer than r = contact.range h repels along x_p - x_q with
// k (1 - gap / r)^2, k = contact.stiffness (G_a + G_b) / 2 s^(d-1), s the
// mean spacing of the two (and a particle and a wall with G_a, s_a); the
// force grows further at negative gap (overlap). A body's total F_a is then
// spread over its particles by volume, F_a V_p / V_a: the contact moves the
// body as a whole and does not tear at the particles that touch. A pair
// adds +f to one body and -f to the other, so the forces between bodies sum
// to zero to round-off; the wall force is the wall's reaction.
#pragma once

#include "core/base/Comm.hpp"
#include "core/solid/ReferenceBoundary.hpp"
#include "core/state/CaseParameters.hpp"
#include "core/state/SimulationState.hpp"
#include "particles/Transfer.hpp"

#include <array>
#include <limits>
#include <vector>

namespace cubefsi {

class BodyContact {
public:
    BodyContact(const std::vector<SolidConfig>& solids, const ContactConfig& contact,
                const BoundaryConfig& boundary, const SimulationState& state);

    // Gathers the boundary particles and evaluates gaps and forces.
    // solidFraction: phi at every particle (one component). Collective.
    void evaluate(const Comm& comm, const ParticleValues& solidFraction);

    // Per body, after evaluate(): the smallest gap to a wall and to another
    // body (infinity when there is none within the search reach, (2 +
    // contact.range) h).
    const std::vector<double>& wallGaps() const { return m_wallGap; }
    const std::vector<double>& bodyGaps() const { return m_bodyGap; }
    // Per body, after evaluate(): the total contact force (zero with contact off).
    const std::vector<Vec3>& forces() const { return m_force; }
    // Adds wall forces evaluated elsewhere (per body; contact.walls: cells),
    // after evaluate().
    void addWallForces(const std::vector<Vec3>& wall);

    static constexpr double kNone = std::numeric_limits<double>::infinity();
    // A particle with a smaller solid fraction around it is not part of a
    // body's continuum (an undisturbed surface row has about 0.6; a lone
    // marker a quarter of a cell's volume or less).
    static constexpr double kAttachedFraction = 0.4;

private:
    struct Point {
        Vec3 x;
        int body;
    };
    // One body's cap binned on cells of a given side, at the periodic images
    // nearest to a reference point, for the pair search (pairTerms).
    class CapBins {
    public:
        // Bins `cap` at its images nearest to the first point of `first`
        // (the cap it will be paired with). False when `first` spans too
        // much of a periodic axis for its images to be unique (the caller
        // then pairs every point).
        bool build(const std::vector<Point>& points, const std::vector<std::size_t>& first,
                   const std::vector<std::size_t>& cap, double side, const BodyContact& contact);
        // x at its image nearest to the reference.
        Vec3 image(const Vec3& x) const;
        // fn(image) for the cap's points in the 3^d cells around y (an
        // image), cell by cell, each cell in cap order.
        template <class Fn> void forEachNear(const Vec3& y, Fn&& fn) const;

    private:
        std::size_t cellIndex(const Vec3& y) const;
        int m_dim = 3;
        double m_side = 1.0;
        Vec3 m_reference = Vec3::Zero(), m_lo = Vec3::Zero();
        double m_length[3] = {0.0, 0.0, 0.0}; // period along each axis, 0 where not periodic
        int m_n[3] = {1, 1, 1};
        std::vector<Vec3> m_position;      // per cap point: its image
        std::vector<std::size_t> m_cellOf; // per cap point: its cell
        std::vector<std::size_t> m_start, m_items;
    };

    std::vector<Point> gather(const Comm& comm, const ParticleValues& solidFraction) const;
    void wallTerms(const Comm& comm, const ParticleValues& solidFraction);
    void pairTerms(const std::vector<Point>& points);
    // The repulsion of a gap (0 beyond the range).
    double push(double gap, double stiffness) const;
    // x_p - x_q, the nearest image across periodic axes.
    Vec3 separation(const Vec3& p, const Vec3& q) const;

    const SimulationState& m_state;
    ReferenceBoundary m_boundaryParticles;
    bool m_forcesOn;
    bool m_wallForcesOn; // contact.walls: particles
    int m_dim;
    double m_range;                      // r, length
    double m_reach;                      // search reach of the body gaps
    double m_stiffness;                  // contact.stiffness
    std::vector<double> m_spacing;       // per body: mean particle spacing s_b
    std::vector<double> m_shear;         // per body: G_b
    std::vector<double> m_wallStiffness; // per body: contact.stiffness G_b s_b^(d-1)
    std::array<bool, 3> m_periodic{};
    std::array<bool, kNumFaces> m_wall{};
    Vec3 m_lo, m_hi;
    std::vector<double> m_wallGap, m_bodyGap;
    std::vector<Vec3> m_force;
    CapBins m_bins; // scratch of pairTerms
};

} // namespace cubefsi
