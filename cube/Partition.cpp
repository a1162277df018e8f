#include "cube/Partition.hpp"

#include "core/base/Comm.hpp"
#include "core/base/Error.hpp"

#include <metis.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>

namespace cubefsi {

namespace {

// Face adjacency of the cube lattice as a METIS CSR graph: self loops (a
// periodic direction of one cube) dropped, parallel edges (two cubes that meet
// through both periodic faces) merged by summing their weights.
struct CubeGraph {
    std::vector<idx_t> xadj{0};
    std::vector<idx_t> adjncy;
    std::vector<idx_t> adjwgt;
};

long long faceCells(const CubeGrid& grid) {
    return grid.dimension() == 3 ? static_cast<long long>(grid.cellsPerCube()) * grid.cellsPerCube()
                                 : grid.cellsPerCube();
}

std::vector<std::map<int, long long>> faceAdjacency(const CubeGrid& grid) {
    std::vector<std::map<int, long long>> adj(static_cast<std::size_t>(grid.numCubes()));
    const long long w = faceCells(grid);
    for (int c = 0; c < grid.numCubes(); ++c) {
        for (int axis = 0; axis < grid.dimension(); ++axis) {
            for (int side = -1; side <= 1; side += 2) {
                Offset o{{0, 0, 0}};
                o.d[axis] = side;
                const int n = grid.neighbour(c, o);
                if (n >= 0 && n != c) {
                    adj[static_cast<std::size_t>(c)][n] += w;
                }
            }
        }
    }
    return adj;
}

CubeGraph buildGraph(const CubeGrid& grid) {
    CubeGraph g;
    for (const auto& row : faceAdjacency(grid)) {
        for (const auto& [n, w] : row) {
            g.adjncy.push_back(static_cast<idx_t>(n));
            g.adjwgt.push_back(static_cast<idx_t>(w));
        }
        g.xadj.push_back(static_cast<idx_t>(g.adjncy.size()));
    }
    return g;
}

std::vector<long long> vertexWeights(const CubeGrid& grid, const std::vector<long long>& extra) {
    std::vector<long long> w(static_cast<std::size_t>(grid.numCubes()), grid.cellsPerCubeTotal());
    if (!extra.empty()) {
        if (extra.size() != w.size()) {
            throw InternalError("Partition: one extra weight per cube expected");
        }
        for (std::size_t c = 0; c < w.size(); ++c) {
            w[c] += extra[c];
        }
    }
    return w;
}

// Contiguous runs of the lexicographic cube order with balanced weight: the
// fallback when METIS leaves a part empty (tiny graphs).
std::vector<int> contiguousOwners(const std::vector<long long>& weight, int numParts) {
    long long total = 0;
    for (long long w : weight) {
        total += w;
    }
    std::vector<int> owner(weight.size(), 0);
    long long acc = 0;
    const int n = static_cast<int>(weight.size());
    for (int c = 0; c < n; ++c) {
        // Part p takes cubes while the running weight's midpoint is in its share,
        // but always leaves at least one cube for each later part.
        int p = static_cast<int>(((2 * acc + weight[static_cast<std::size_t>(c)]) * numParts) /
                                 (2 * total));
        p = std::min(p, numParts - 1);
        p = std::max(p, numParts - (n - c));
        if (c > 0) {
            p = std::max(p, owner[static_cast<std::size_t>(c - 1)]);
            p = std::min(p, owner[static_cast<std::size_t>(c - 1)] + 1);
        }
        owner[static_cast<std::size_t>(c)] = p;
        acc += weight[static_cast<std::size_t>(c)];
    }
    return owner;
}

// Heaviest part weight first, then edge cut: lower is better.
struct Quality {
    long long maxWeight;
    long long edgeCut;
    bool operator<(const Quality& o) const {
        return maxWeight != o.maxWeight ? maxWeight < o.maxWeight : edgeCut < o.edgeCut;
    }
};

long long maxLoad(const std::vector<long long>& weight, int numParts,
                  const std::vector<int>& owner) {
    std::vector<long long> load(static_cast<std::size_t>(numParts), 0);
    for (std::size_t c = 0; c < owner.size(); ++c) {
        load[static_cast<std::size_t>(owner[c])] += weight[c];
    }
    return *std::max_element(load.begin(), load.end());
}

Quality quality(const CubeGrid& grid, const std::vector<long long>& weight, int numParts,
                const std::vector<int>& owner) {
    long long cut = 0;
    const auto adj = faceAdjacency(grid);
    for (std::size_t c = 0; c < adj.size(); ++c) {
        for (const auto& [n, w] : adj[c]) {
            if (static_cast<std::size_t>(n) > c && owner[static_cast<std::size_t>(n)] != owner[c]) {
                cut += w;
            }
        }
    }
    return Quality{maxLoad(weight, numParts, owner), cut};
}

// The step-time model used to choose between partitions when a second
// weight (particles) is given: the stages of each kind of work are separated
// by halo exchanges, so a step costs the heaviest part's first weight plus
// the heaviest part's second weight. One particle counts as much as one cell:
// benchmark B1's cell-step of the fluid stages and particle-step of the solid
// stages are close (docs/benchmarks.md, the partition weights).
long long stepCost(const std::vector<long long>& first, const std::vector<long long>& second,
                   int numParts, const std::vector<int>& owner) {
    return maxLoad(first, numParts, owner) + maxLoad(second, numParts, owner);
}

// Greedy balance repair after METIS: move a cube from the heaviest part to a
// lighter face-neighbouring part while that lowers the heavier of the two,
// preferring moves that add the least edge cut. Integer granularity (e.g. 64
// cubes on 3 ranks) is what METIS's bisection tree handles worst.
void rebalance(const CubeGrid& grid, const std::vector<long long>& weight, int numParts,
               std::vector<int>& owner) {
    const auto adj = faceAdjacency(grid);
    std::vector<long long> load(static_cast<std::size_t>(numParts), 0);
    std::vector<int> count(static_cast<std::size_t>(numParts), 0);
    for (std::size_t c = 0; c < owner.size(); ++c) {
        load[static_cast<std::size_t>(owner[c])] += weight[c];
        ++count[static_cast<std::size_t>(owner[c])];
    }
    for (std::size_t iteration = 0; iteration < 4 * owner.size(); ++iteration) {
        const int heavy =
            static_cast<int>(std::max_element(load.begin(), load.end()) - load.begin());
        if (count[static_cast<std::size_t>(heavy)] <= 1) {
            return;
        }
        int bestCube = -1;
        int bestTo = -1;
        long long bestPeak = load[static_cast<std::size_t>(heavy)];
        long long bestCutDelta = 0;
        for (std::size_t c = 0; c < owner.size(); ++c) {
            if (owner[c] != heavy) {
                continue;
            }
            std::map<int, long long> toward; // part -> shared face weight
            long long internal = 0;
            for (const auto& [n, w] : adj[c]) {
                const int p = owner[static_cast<std::size_t>(n)];
                if (p == heavy) {
                    internal += w;
                } else {
                    toward[p] += w;
                }
            }
            for (const auto& [to, shared] : toward) {
                const long long peak = std::max(load[static_cast<std::size_t>(heavy)] - weight[c],
                                                load[static_cast<std::size_t>(to)] + weight[c]);
                const long long cutDelta = internal - shared;
                if (peak < bestPeak ||
                    (peak == bestPeak && bestCube >= 0 && cutDelta < bestCutDelta)) {
                    if (peak < load[static_cast<std::size_t>(heavy)]) {
                        bestCube = static_cast<int>(c);
                        bestTo = to;
                        bestPeak = peak;
                        bestCutDelta = cutDelta;
                    }
                }
            }
        }
        if (bestCube < 0) {
            return;
        }
        const auto c = static_cast<std::size_t>(bestCube);
        load[static_cast<std::size_t>(heavy)] -= weight[c];
        load[static_cast<std::size_t>(bestTo)] += weight[c];
        --count[static_cast<std::size_t>(heavy)];
        ++count[static_cast<std::size_t>(bestTo)];
        owner[c] = bestTo;
    }
}

} // namespace

std::vector<int> Partition::computeOwners(const CubeGrid& grid, int numParts,
                                          const std::vector<long long>& extraWeight,
                                          const std::vector<long long>& secondWeight) {
    const int numCubes = grid.numCubes();
    if (numParts < 1) {
        throw InternalError("Partition: need at least one part");
    }
    if (numParts > numCubes) {
        throw InputError(std::to_string(numParts) + " ranks but only " + std::to_string(numCubes) +
                         " cubes; use at most " + std::to_string(numCubes) +
                         " ranks or more cubes (mesh.cubes)");
    }
    std::vector<long long> weight = vertexWeights(grid, extraWeight);
    if (numParts == 1) {
        return std::vector<int>(static_cast<std::size_t>(numCubes), 0);
    }
    CubeGraph g = buildGraph(grid);
    // A second constraint (the particles' work) is balanced separately from
    // the cells: the stages that do each are separated by halo exchanges, so
    // a step costs the slowest rank's cell work plus the slowest rank's
    // particle work, not the slowest rank's sum.
    long long secondTotal = 0;
    if (!secondWeight.empty()) {
        if (secondWeight.size() != weight.size()) {
            throw InternalError("Partition: one second-constraint weight per cube expected");
        }
        for (long long w : secondWeight) {
            secondTotal += w;
        }
    }
    const bool twoConstraints = secondTotal > 0;
    idx_t nvtxs = numCubes;
    idx_t nparts = numParts;
    idx_t options[METIS_NOPTIONS];
    METIS_SetDefaultOptions(options);
    options[METIS_OPTION_SEED] = 20261213; // fixed: the same owners every run
    options[METIS_OPTION_NUMBERING] = 0;
    options[METIS_OPTION_UFACTOR] = 10; // 1 % load imbalance allowed
    // Cells within 1 %, particles (coarse-grained: whole cubes) within 5 %.
    std::vector<real_t> ubvec = {1.01f, 1.05f};
    // An isolated vertex set (no edges at all) is fine for METIS; the arrays
    // must still be non-null.
    if (g.adjncy.empty()) {
        g.adjncy.push_back(0);
        g.adjwgt.push_back(0);
    }
    auto runMetis = [&](bool recursive, bool both) {
        std::vector<idx_t> part(static_cast<std::size_t>(numCubes), 0);
        idx_t objval = 0;
        idx_t ncon = both ? 2 : 1;
        std::vector<idx_t> w; // METIS may not modify, but the API is non-const
        for (std::size_t c = 0; c < weight.size(); ++c) {
            w.push_back(static_cast<idx_t>(weight[c]));
            if (both) {
                w.push_back(static_cast<idx_t>(secondWeight[c]));
            }
        }
        real_t* ub = both ? ubvec.data() : nullptr;
        const int status =
            recursive ? METIS_PartGraphRecursive(&nvtxs, &ncon, g.xadj.data(), g.adjncy.data(),
                                                 w.data(), nullptr, g.adjwgt.data(), &nparts,
                                                 nullptr, ub, options, &objval, part.data())
                      : METIS_PartGraphKway(&nvtxs, &ncon, g.xadj.data(), g.adjncy.data(), w.data(),
                                            nullptr, g.adjwgt.data(), &nparts, nullptr, ub, options,
                                            &objval, part.data());
        if (status != METIS_OK) {
            throw InternalError("METIS failed with status " + std::to_string(status));
        }
        std::vector<int> owner(part.begin(), part.end());
        std::vector<int> count(static_cast<std::size_t>(numParts), 0);
        for (int p : owner) {
            ++count[static_cast<std::size_t>(p)];
        }
        if (std::find(count.begin(), count.end(), 0) != count.end()) {
            owner = contiguousOwners(weight, numParts);
        }
        if (!both) {
            rebalance(grid, weight, numParts, owner); // single-weight repair only
        }
        return owner;
    };
    // Recursive bisection is usually best for few parts and k-way for many;
    // both are cheap on a cube graph, so take the better of the two.
    const std::vector<int> a = runMetis(true, false);
    const std::vector<int> b = runMetis(false, false);
    const Quality qa = quality(grid, weight, numParts, a);
    const Quality qb = quality(grid, weight, numParts, b);
    const std::vector<int>& cellsOnly = qb < qa ? b : a;
    if (!twoConstraints) {
        return cellsOnly;
    }
    // With particles: the two-constraint partitions compete with the
    // cells-only one by the step-time model, and only if they keep the cells
    // within 5 % of the cells-only partition's heaviest part: where the
    // particles sit in few cubes per part (a small body on thousands of
    // ranks) METIS trades much cell balance for them, and the fluid work,
    // which every cell does, must not pay for the solid's.
    std::vector<int> best = cellsOnly;
    long long bestCost = stepCost(weight, secondWeight, numParts, cellsOnly);
    const long long cellsLimit = maxLoad(weight, numParts, cellsOnly) * 105 / 100;
    for (const bool recursive : {true, false}) {
        std::vector<int> owner = runMetis(recursive, true);
        const long long cost = stepCost(weight, secondWeight, numParts, owner);
        if (cost < bestCost && maxLoad(weight, numParts, owner) <= cellsLimit) {
            bestCost = cost;
            best = std::move(owner);
        }
    }
    return best;
}

std::vector<int> Partition::matchLabels(const std::vector<int>& owners,
                                        const std::vector<int>& current, int numParts) {
    if (owners.size() != current.size()) {
        throw InternalError("Partition::matchLabels: one owner per cube expected in both");
    }
    // Cubes shared by (new part, current part); only pairs that occur, so
    // the work follows the cubes, not numParts^2.
    std::map<std::pair<int, int>, long long> overlap;
    for (std::size_t c = 0; c < owners.size(); ++c) {
        ++overlap[{owners[c], current[c]}];
    }
    std::vector<std::pair<long long, std::pair<int, int>>> pairs;
    for (const auto& [parts, count] : overlap) {
        pairs.push_back({-count, parts}); // largest first, then by labels: deterministic
    }
    std::sort(pairs.begin(), pairs.end());
    std::vector<int> label(static_cast<std::size_t>(numParts), -1);
    std::vector<char> taken(static_cast<std::size_t>(numParts), 0);
    for (const auto& [count, parts] : pairs) {
        const auto [part, old] = parts;
        if (label[static_cast<std::size_t>(part)] < 0 &&
            taken[static_cast<std::size_t>(old)] == 0) {
            label[static_cast<std::size_t>(part)] = old;
            taken[static_cast<std::size_t>(old)] = 1;
        }
    }
    int next = 0;
    for (int& l : label) {
        if (l < 0) {
            while (taken[static_cast<std::size_t>(next)] != 0) {
                ++next;
            }
            l = next;
            taken[static_cast<std::size_t>(next)] = 1;
        }
    }
    std::vector<int> relabelled(owners.size());
    for (std::size_t c = 0; c < owners.size(); ++c) {
        relabelled[c] = label[static_cast<std::size_t>(owners[c])];
    }
    return relabelled;
}

Partition::Partition(const CubeGrid& grid, std::vector<int> owners, int numParts, int myRank)
    : m_numParts(numParts), m_myRank(myRank), m_owner(std::move(owners)) {
    if (static_cast<int>(m_owner.size()) != grid.numCubes()) {
        throw InternalError("Partition: one owner per cube expected");
    }
    m_localIndex.assign(m_owner.size(), -1);
    std::vector<int> next(static_cast<std::size_t>(numParts), 0);
    for (std::size_t c = 0; c < m_owner.size(); ++c) {
        const int p = m_owner[c];
        if (p < 0 || p >= numParts) {
            throw InternalError("Partition: owner out of range");
        }
        m_localIndex[c] = next[static_cast<std::size_t>(p)]++;
        if (p == myRank) {
            m_myCubes.push_back(static_cast<int>(c));
        }
    }
}

Partition Partition::build(const CubeGrid& grid, const Comm& comm,
                           const std::vector<long long>& extraWeight,
                           const std::vector<long long>& secondWeight) {
    std::vector<int> owners(static_cast<std::size_t>(grid.numCubes()), 0);
    int failed = 0;
    std::string message;
    if (comm.isRoot()) {
        try {
            owners = computeOwners(grid, comm.size(), extraWeight, secondWeight);
        } catch (const Error& e) {
            failed = static_cast<int>(e.code());
            message = e.what();
        }
    }
    MPI_Bcast(&failed, 1, MPI_INT, 0, comm.raw());
    if (failed != 0) {
        comm.broadcast(message);
        throw Error(message, static_cast<ExitCode>(failed));
    }
    MPI_Bcast(owners.data(), grid.numCubes(), MPI_INT, 0, comm.raw());
    return Partition(grid, std::move(owners), comm.size(), comm.rank());
}

PartitionStats Partition::stats(const CubeGrid& grid,
                                const std::vector<long long>& extraWeight) const {
    PartitionStats s;
    const auto np = static_cast<std::size_t>(m_numParts);
    s.cubesPerRank.assign(np, 0);
    s.cellsPerRank.assign(np, 0);
    s.weightPerRank.assign(np, 0);
    const std::vector<long long> weight = vertexWeights(grid, extraWeight);
    std::vector<std::set<int>> partners(np);
    for (int c = 0; c < grid.numCubes(); ++c) {
        const auto p = static_cast<std::size_t>(owner(c));
        ++s.cubesPerRank[p];
        s.cellsPerRank[p] += grid.cellsPerCubeTotal();
        s.weightPerRank[p] += weight[static_cast<std::size_t>(c)];
        for (const Offset& o : grid.offsets()) {
            const int n = grid.neighbour(c, o);
            if (n >= 0 && owner(n) != owner(c)) {
                partners[p].insert(owner(n));
            }
        }
    }
    const auto adj = faceAdjacency(grid);
    s.haloFaceCellsPerRank.assign(np, 0);
    for (int c = 0; c < grid.numCubes(); ++c) {
        for (const auto& [n, w] : adj[static_cast<std::size_t>(c)]) {
            if (owner(n) != owner(c)) {
                s.haloFaceCellsPerRank[static_cast<std::size_t>(owner(c))] += w;
                if (n > c) {
                    s.edgeCut += w;
                }
            }
        }
    }
    long long total = 0;
    long long worst = 0;
    for (long long w : s.weightPerRank) {
        total += w;
        worst = std::max(worst, w);
    }
    s.imbalance = static_cast<double>(worst) * m_numParts / static_cast<double>(total) - 1.0;
    for (const auto& set : partners) {
        s.neighbourRanks.emplace_back(set.begin(), set.end());
    }
    return s;
}

} // namespace cubefsi
