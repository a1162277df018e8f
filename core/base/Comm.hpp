// Comm: a thin RAII-free handle on an MPI communicator with the handful of
// collectives cubefsi uses. MpiSession owns MPI_Init/MPI_Finalize.
// All reductions are collective over the communicator. sumReproducible()
// adds exactly (ExactSum), so its result does not depend on the rank count,
// the order of the values or MPI's reduction tree.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace cubefsi {

class ExactSum;

class MpiSession {
public:
    MpiSession(int* argc, char*** argv);
    ~MpiSession();
    MpiSession(const MpiSession&) = delete;
    MpiSession& operator=(const MpiSession&) = delete;
};

class Comm {
public:
    explicit Comm(MPI_Comm comm = MPI_COMM_WORLD);

    MPI_Comm raw() const { return m_comm; }
    int rank() const { return m_rank; }
    int size() const { return m_size; }
    bool isRoot() const { return m_rank == 0; }

    void barrier() const;
    double sum(double local) const;
    long long sum(long long local) const;
    // Element-wise sum over ranks (every rank passes the same length).
    std::vector<long long> sumEach(const std::vector<long long>& local) const;
    double max(double local) const;
    double min(double local) const;
    long long max(long long local) const;
    int min(int local) const;
    // Element-wise minimum / maximum over ranks (every rank passes the same length).
    std::vector<double> minEach(const std::vector<double>& local) const;
    std::vector<double> maxEach(const std::vector<double>& local) const;
    bool anyTrue(bool local) const;
    bool allTrue(bool local) const;
    // The sum of every rank's values, bit-identical for any rank count and
    // any distribution of the values over ranks (exact accumulation, one
    // allreduce of ExactSum::kLimbs + 1 integers). Callers pass per-cube
    // partial sums, each computed in the cube's own fixed order.
    double sumReproducible(const std::vector<double>& values) const;
    // The same for several sums at once (one allreduce): each rank passes its
    // accumulators, the same number everywhere; they are normalised in place.
    std::vector<double> sumExactly(std::vector<ExactSum>& partials) const;
    void broadcast(std::string& text, int root = 0) const;
    // root's values into every rank's `values` (the same length everywhere).
    void broadcast(std::span<int> values, int root) const;
    void broadcast(double& value, int root) const;
    std::vector<long long> allGather(long long local) const;
    // Every rank's values, concatenated in rank order, on every rank (one
    // MPI_Allgatherv; lengths may differ between ranks).
    std::vector<double> allGatherv(const std::vector<double>& local) const;
    std::vector<std::int64_t> allGatherv(const std::vector<std::int64_t>& local) const;

private:
    MPI_Comm m_comm;
    int m_rank = 0;
    int m_size = 1;
};

} // namespace cubefsi
