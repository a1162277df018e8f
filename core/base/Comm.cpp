#include "Comm.hpp"

#include "CommCounters.hpp"
#include "Error.hpp"
#include "ExactSum.hpp"

#include <algorithm>
#include <cstdint>
#include <tuple>

namespace cubefsi {

MpiSession::MpiSession(int* argc, char*** argv) {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {
        MPI_Init(argc, argv);
    }
}

MpiSession::~MpiSession() {
    int finalised = 0;
    MPI_Finalized(&finalised);
    if (!finalised) {
        MPI_Finalize();
    }
}

Comm::Comm(MPI_Comm comm) : m_comm(comm) {
    MPI_Comm_rank(m_comm, &m_rank);
    MPI_Comm_size(m_comm, &m_size);
}

void Comm::barrier() const {
    MPI_Barrier(m_comm);
}

double Comm::sum(double local) const {
    double global = 0.0;
    countCollective(sizeof(local));
    MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_SUM, m_comm);
    return global;
}

long long Comm::sum(long long local) const {
    long long global = 0;
    countCollective(sizeof(local));
    MPI_Allreduce(&local, &global, 1, MPI_LONG_LONG, MPI_SUM, m_comm);
    return global;
}

std::vector<long long> Comm::sumEach(const std::vector<long long>& local) const {
    std::vector<long long> global(local.size(), 0);
    countCollective(local.size() * sizeof(long long));
    MPI_Allreduce(local.data(), global.data(), static_cast<int>(local.size()), MPI_LONG_LONG,
                  MPI_SUM, m_comm);
    return global;
}

double Comm::max(double local) const {
    double global = 0.0;
    countCollective(sizeof(local));
    MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_MAX, m_comm);
    return global;
}

double Comm::min(double local) const {
    double global = 0.0;
    countCollective(sizeof(local));
    MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_MIN, m_comm);
    return global;
}

long long Comm::max(long long local) const {
    long long global = 0;
    countCollective(sizeof(local));
    MPI_Allreduce(&local, &global, 1, MPI_LONG_LONG, MPI_MAX, m_comm);
    return global;
}

int Comm::min(int local) const {
    int global = 0;
    countCollective(sizeof(local));
    MPI_Allreduce(&local, &global, 1, MPI_INT, MPI_MIN, m_comm);
    return global;
}

namespace {

std::vector<double> reduceEach(const std::vector<double>& local, MPI_Op op, MPI_Comm comm) {
    std::vector<double> global(local.size(), 0.0);
    countCollective(static_cast<double>(local.size() * sizeof(double)));
    MPI_Allreduce(local.data(), global.data(), static_cast<int>(local.size()), MPI_DOUBLE, op,
                  comm);
    return global;
}

} // namespace

std::vector<double> Comm::minEach(const std::vector<double>& local) const {
    return reduceEach(local, MPI_MIN, m_comm);
}

std::vector<double> Comm::maxEach(const std::vector<double>& local) const {
    return reduceEach(local, MPI_MAX, m_comm);
}

bool Comm::anyTrue(bool local) const {
    int l = local ? 1 : 0;
    int g = 0;
    countCollective(sizeof(l));
    MPI_Allreduce(&l, &g, 1, MPI_INT, MPI_LOR, m_comm);
    return g != 0;
}

bool Comm::allTrue(bool local) const {
    int l = local ? 1 : 0;
    int g = 0;
    countCollective(sizeof(l));
    MPI_Allreduce(&l, &g, 1, MPI_INT, MPI_LAND, m_comm);
    return g != 0;
}

double Comm::sumReproducible(const std::vector<double>& values) const {
    ExactSum sum;
    for (double v : values) {
        sum.add(v);
    }
    sum.normalise(); // each limb in [0, 2^32): an allreduce over < 2^31 ranks cannot overflow
    ExactSum total;
    countCollective(8.0 * static_cast<double>(sum.limbs().size()));
    MPI_Allreduce(sum.limbs().data(), total.limbs().data(), static_cast<int>(sum.limbs().size()),
                  MPI_INT64_T, MPI_SUM, m_comm);
    return total.toDouble();
}

std::vector<double> Comm::sumExactly(std::vector<ExactSum>& partials) const {
    // Normalised limbs add as integers over ranks without overflow.
    constexpr std::size_t kWords = std::tuple_size_v<ExactSum::Limbs>;
    std::vector<std::int64_t> limbs(partials.size() * kWords);
    for (std::size_t q = 0; q < partials.size(); ++q) {
        partials[q].normalise();
        std::copy(partials[q].limbs().begin(), partials[q].limbs().end(),
                  limbs.begin() + static_cast<long>(q * kWords));
    }
    countCollective(8.0 * static_cast<double>(limbs.size()));
    MPI_Allreduce(MPI_IN_PLACE, limbs.data(), static_cast<int>(limbs.size()), MPI_INT64_T, MPI_SUM,
                  m_comm);
    std::vector<double> totals(partials.size());
    for (std::size_t q = 0; q < partials.size(); ++q) {
        ExactSum total;
        std::copy(limbs.begin() + static_cast<long>(q * kWords),
                  limbs.begin() + static_cast<long>((q + 1) * kWords), total.limbs().begin());
        totals[q] = total.toDouble();
    }
    return totals;
}

void Comm::broadcast(std::string& text, int root) const {
    long long n = static_cast<long long>(text.size());
    MPI_Bcast(&n, 1, MPI_LONG_LONG, root, m_comm);
    text.resize(static_cast<std::size_t>(n));
    if (n > 0) {
        MPI_Bcast(text.data(), static_cast<int>(n), MPI_CHAR, root, m_comm);
    }
}

void Comm::broadcast(std::span<int> values, int root) const {
    countCollective(static_cast<double>(values.size() * sizeof(int)));
    MPI_Bcast(values.data(), static_cast<int>(values.size()), MPI_INT, root, m_comm);
}

void Comm::broadcast(double& value, int root) const {
    countCollective(sizeof(value));
    MPI_Bcast(&value, 1, MPI_DOUBLE, root, m_comm);
}

namespace {

template <class T>
std::vector<T> gatherAll(const std::vector<T>& local, MPI_Datatype type, MPI_Comm comm, int size) {
    const int n = static_cast<int>(local.size());
    std::vector<int> counts(static_cast<std::size_t>(size));
    MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
    std::vector<int> displs(counts.size(), 0);
    for (std::size_t r = 1; r < counts.size(); ++r) {
        displs[r] = displs[r - 1] + counts[r - 1];
    }
    std::vector<T> all(static_cast<std::size_t>(displs.back() + counts.back()));
    MPI_Allgatherv(local.data(), n, type, all.data(), counts.data(), displs.data(), type, comm);
    return all;
}

} // namespace

std::vector<double> Comm::allGatherv(const std::vector<double>& local) const {
    countCollective(8.0 * static_cast<double>(local.size()));
    return gatherAll(local, MPI_DOUBLE, m_comm, m_size);
}

std::vector<std::int64_t> Comm::allGatherv(const std::vector<std::int64_t>& local) const {
    countCollective(8.0 * static_cast<double>(local.size()));
    return gatherAll(local, MPI_INT64_T, m_comm, m_size);
}

std::vector<long long> Comm::allGather(long long local) const {
    std::vector<long long> all(static_cast<std::size_t>(m_size));
    MPI_Allgather(&local, 1, MPI_LONG_LONG, all.data(), 1, MPI_LONG_LONG, m_comm);
    return all;
}

} // namespace cubefsi
