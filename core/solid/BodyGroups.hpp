// BodyGroups: the bodies split into groups whose particles' deposits cannot
// share a cell, so that one deposit per group stands for one per body.
//
// Each body's box is the bounding box of its particles' positions (from all
// ranks); two bodies conflict when their boxes, each widened by `reach`, meet
// (through the nearest periodic image). Bodies are coloured greedily in index
// order, each taking the lowest group that holds no conflicting body, so every
// rank forms the same groups. Within a group the widened boxes are disjoint:
// a cell whose centre lies in one of them belongs to that body alone, and a
// deposit of the group's particles is, cell by cell, the deposit of that
// body's particles, bit for bit (no other particle of the group reaches it).
//
// Contract: `reach` is at least the reach of every deposit kernel the groups
// stand in for, walls' mirror cells included (the quadratic B-spline reaches
// 1.5 cells). A body straddling a periodic seam has a box as long as the
// domain along that axis; it then conflicts with every body meeting it along
// the other axes, which costs groups, never correctness.
#pragma once

#include "core/base/Comm.hpp"
#include "core/base/Types.hpp"
#include "cube/CubeGrid.hpp"
#include "particles/ParticleContainer.hpp"

#include <array>
#include <span>
#include <vector>

namespace cubefsi {

// The distance between the intervals [lo1, hi1] and [lo2, hi2] on an axis of
// the given length, through the nearest image when the axis is periodic
// (0 when they overlap).
double intervalGap(double lo1, double hi1, double lo2, double hi2, double length, bool periodic);

class BodyGroups {
public:
    BodyGroups(const CubeGrid& grid, int bodies, double reach);

    // Collective: the boxes from the particles of every rank, then the groups.
    void update(const ParticleContainer& particles, const Comm& comm);

    int numGroups() const { return static_cast<int>(m_members.size()); }
    // groupOfBody()[b]: b's group (for BodySelection).
    std::span<const int> groupOfBody() const { return m_groupOf; }
    // The bodies of group g, in index order.
    std::span<const int> members(int group) const {
        return m_members[static_cast<std::size_t>(group)];
    }
    // The body of group g whose widened box holds x, or -1 (see above);
    // `hint` (a body, e.g. the last answer) is tried first.
    int bodyAt(int group, const Vec3& x, int hint = -1) const;
    // The same for a cell holding a deposit of the group, which lies in one
    // box by the contract; InternalError when it does not. A group of one
    // body gives that body without a look at the boxes.
    int depositingBody(int group, const Vec3& x, int hint = -1) const;
    // The bounding box of body b's particles (lo > hi for a body without any).
    const Vec3& boxLo(int body) const { return m_lo[static_cast<std::size_t>(body)]; }
    const Vec3& boxHi(int body) const { return m_hi[static_cast<std::size_t>(body)]; }

private:
    bool withinWidened(int body, const Vec3& x) const;

    int m_dim;
    int m_bodies;
    double m_reach;
    Vec3 m_length;
    std::array<bool, 3> m_periodic{};
    std::vector<Vec3> m_lo, m_hi; // per body; empty bodies have lo > hi
    std::vector<int> m_groupOf;
    std::vector<std::vector<int>> m_members;
};

} // namespace cubefsi
