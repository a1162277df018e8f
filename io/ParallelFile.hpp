// One HDF5 file written by all ranks through MPI-IO, and what makes such a
// write safe:
//   - it is written as `path.tmp` and renamed to `path` only when complete, so
//     a kill or a failure leaves any earlier file of that name untouched;
//   - before anything is created, rank 0 checks that the file system has room
//     for the expected size;
//   - a failure on any rank is agreed on (agree() is collective): every rank
//     throws the same IoError at the same point, so the collective closes that
//     follow match and no rank waits for another forever;
//   - a failed write closes the file on all ranks and removes the .tmp.
// Checkpoints ask for checksums: every data set is chunked with HDF5's
// Fletcher32 filter (parallel HDF5 filters need collective writes, which
// writeRows does), and the file format's own metadata checksums cover the
// headers and attributes.
#pragma once

#include "core/base/Comm.hpp"
#include "io/Hdf5.hpp"

#include <string>
#include <vector>

namespace cubefsi::hdf5 {

class ParallelFile {
public:
    // `kind` names the file in messages ("checkpoint", "snapshot").
    ParallelFile(const std::string& path, const Comm& comm, const std::string& kind,
                 double expectedBytes, bool checksums);
    ParallelFile(const ParallelFile&) = delete;
    ParallelFile& operator=(const ParallelFile&) = delete;
    ~ParallelFile();

    hid_t get() const { return m_file; }
    const Comm& comm() const { return m_comm; }
    bool checksums() const { return m_checksums; }

    // Records a failure on this rank (local); `what` names the data set or step.
    void fail(const std::string& what);
    // Collective: when any rank failed, throws on every rank an IoError naming
    // the file, the first failure (lowest rank) and the system's reason.
    void agree();
    // Collective: flushes, closes, renames the .tmp to the final path.
    void commit();

private:
    void closeAndRemove();

    std::string m_path, m_tmp, m_kind;
    Comm m_comm;
    bool m_checksums;
    hid_t m_file = -1;
    std::string m_failure;
    bool m_agreedFailure = false, m_committed = false;
};

// Collective: writes a [totalRows, width] data set (width 1: 1D) from each
// rank's blocks, chunked and checksummed when the file asks for it. Defined
// for T = int, long long, double.
template <class T>
void writeRows(ParallelFile& file, hid_t group, const char* name, hsize_t totalRows, hsize_t width,
               const RowBlocks& blocks, const std::vector<T>& local);

// The HDF5 error stack's innermost reasons (e.g. the system's "No space left
// on device"), for messages; empty when the stack is empty.
std::string errorStackText();

// Free bytes for an unprivileged writer in the file system holding `path`
// (the nearest existing parent); negative when unknown.
double freeBytes(const std::string& path);

} // namespace cubefsi::hdf5
