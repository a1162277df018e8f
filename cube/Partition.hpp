// Partition: which rank owns each cube. METIS on the cube adjacency graph
// (vertex weight = cells + optional extra per cube, edge weight = cells on the
// shared face); recursive bisection and k-way, the better kept, fixed seed.
// With a second weight per cube (the marker particles), METIS multi-constraint
// partitions (cells within 1 %, the second within 5 %) compete with the
// cells-only one by a step-time model, heaviest part's cells + heaviest
// part's particles (the two kinds of work are separated by halo exchanges),
// if they keep the heaviest part's cells within 5 % of the cells-only one.
// One part skips METIS. Owners are computed on rank 0 and broadcast, so every
// rank holds the identical map. Owned cubes are listed in increasing id order;
// a cube's position in that list is its local index in every Field.
#pragma once

#include "cube/CubeGrid.hpp"

#include <vector>

namespace cubefsi {

class Comm;

struct PartitionStats {
    std::vector<int> cubesPerRank;
    std::vector<long long> cellsPerRank;
    std::vector<long long> weightPerRank;
    double imbalance = 0.0; // max weight / mean weight - 1
    long long edgeCut = 0;  // cells on cube faces whose two sides have different owners
    // Per rank: cells on its cubes' faces whose other side another rank owns
    // (what one exchange of one ghost layer of one field sends, edges and
    // corners aside).
    std::vector<long long> haloFaceCellsPerRank;
    std::vector<std::vector<int>> neighbourRanks; // halo partners per rank (26/8-neighbourhood)
};

class Partition {
public:
    // Explicit owners (tests, reading a checkpoint written elsewhere).
    Partition(const CubeGrid& grid, std::vector<int> owners, int numParts, int myRank);

    // Collective: rank 0 partitions, all ranks receive the same owners.
    // extraWeight adds to each cube's cells; secondWeight (empty or all zero:
    // none) is balanced as its own constraint.
    static Partition build(const CubeGrid& grid, const Comm& comm,
                           const std::vector<long long>& extraWeight = {},
                           const std::vector<long long>& secondWeight = {});
    // Serial and deterministic: the owners for numParts parts.
    static std::vector<int> computeOwners(const CubeGrid& grid, int numParts,
                                          const std::vector<long long>& extraWeight = {},
                                          const std::vector<long long>& secondWeight = {});

    // The same parts as `owners`, renumbered so that as many cells as
    // possible keep the owner they have in `current` (greedy on the largest
    // overlaps): a new partition's quality does not depend on its labels, the
    // cost of moving to it does. Serial and deterministic.
    static std::vector<int> matchLabels(const std::vector<int>& owners,
                                        const std::vector<int>& current, int numParts);

    int numParts() const { return m_numParts; }
    int myRank() const { return m_myRank; }
    int owner(int cube) const { return m_owner[static_cast<std::size_t>(cube)]; }
    const std::vector<int>& owners() const { return m_owner; }
    const std::vector<int>& myCubes() const { return m_myCubes; }
    int numMyCubes() const { return static_cast<int>(m_myCubes.size()); }
    // Local index of a cube on its owner (its rank in that owner's id order).
    int localIndex(int cube) const { return m_localIndex[static_cast<std::size_t>(cube)]; }
    bool isMine(int cube) const { return owner(cube) == m_myRank; }

    PartitionStats stats(const CubeGrid& grid,
                         const std::vector<long long>& extraWeight = {}) const;

private:
    int m_numParts;
    int m_myRank;
    std::vector<int> m_owner;
    std::vector<int> m_localIndex;
    std::vector<int> m_myCubes;
};

} // namespace cubefsi
