#include "io/ParallelFile.hpp"

#include "io/Paths.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>

namespace cubefsi::hdf5 {

namespace {

// Chunks of about 1 MiB: large enough for the filter's cost to vanish, small
// enough that a damaged byte condemns little and memory stays bounded.
constexpr double kChunkBytes = 1 << 20;

std::string megabytes(double bytes) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f MiB", bytes / (1024.0 * 1024.0));
    return text;
}

herr_t collectReason(unsigned depth, const H5E_error2_t* error, void* data) {
    auto* text = static_cast<std::string*>(data);
    // Innermost first: the lowest layers (the file driver, the system call)
    // say why; the outer ones only that a write failed.
    if (depth < 2 && error->desc != nullptr && error->desc[0] != '\0') {
        *text += (text->empty() ? "" : "; ") + std::string(error->desc);
    }
    return 0;
}

// Data plus 10 % and 1 MiB for HDF5's metadata and chunk indexes.
double reservedBytes(double expectedBytes) {
    return 1.1 * expectedBytes + 1024.0 * 1024.0;
}

// Allocates `bytes` for the file (its size grows; HDF5 trims it to what it
// wrote when it closes the file). A file system without fallocate (some
// parallel ones) is left to the free-space check alone.
std::string reserve(const std::string& path, double bytes) {
    const int fd = ::open(path.c_str(), O_WRONLY);
    if (fd < 0) {
        return "cannot open '" + path + "': " + std::strerror(errno);
    }
    struct stat before {};
    fstat(fd, &before);
    std::string problem;
    if (fallocate(fd, 0, 0, static_cast<off_t>(bytes)) != 0 && errno != EOPNOTSUPP &&
        errno != ENOSYS) {
        problem =
            "cannot reserve " + megabytes(bytes) + " for '" + path + "': " + std::strerror(errno);
        // Give back what was reserved, so the close can still write the metadata.
        if (ftruncate(fd, before.st_size) != 0) {
            problem += std::string("; ") + std::strerror(errno);
        }
    }
    ::close(fd);
    return problem;
}

// HDF5 only ever extends a file: cut what reserve() added beyond the end of
// the data HDF5 allocated (its EOA, which the superblock records).
void trimReservation(const std::string& path) {
    haddr_t end = 0;
    {
        H5Id file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
        if (!file.valid() || H5Fget_eoa(file.get(), &end) < 0) {
            return;
        }
    }
    std::error_code ec;
    if (end > 0 && std::filesystem::file_size(path, ec) > end && !ec) {
        std::filesystem::resize_file(path, end, ec);
    }
}

} // namespace

std::string errorStackText() {
    std::string text;
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collectReason, &text);
    return text;
}

double freeBytes(const std::string& path) {
    std::error_code ec;
    const std::filesystem::path at = nearestExistingPath(path, ec);
    struct statvfs fs {};
    if (ec || statvfs(at.c_str(), &fs) != 0) {
        return -1.0;
    }
    return static_cast<double>(fs.f_bavail) * static_cast<double>(fs.f_frsize);
}

ParallelFile::ParallelFile(const std::string& path, const Comm& comm, const std::string& kind,
                           double expectedBytes, bool checksums)
    : m_path(path), m_tmp(path + ".tmp"), m_kind(kind), m_comm(comm), m_checksums(checksums) {
    silenceHdf5();
    std::string problem;
    if (comm.isRoot()) {
        const std::filesystem::path dir = std::filesystem::path(path).parent_path();
        std::error_code ec;
        std::filesystem::create_directories(dir, ec);
        const double need = reservedBytes(expectedBytes);
        const double free = freeBytes(dir.string());
        if (ec) {
            problem = kind + ": cannot create the folder '" + dir.string() + "': " + ec.message();
        } else if (free >= 0.0 && free < need) {
            problem = kind + ": not enough space for '" + path + "': it needs about " +
                      megabytes(need) + ", the file system has " + megabytes(free) +
                      " free (No space left on device)";
        }
    }
    comm.broadcast(problem);
    if (!problem.empty()) {
        throw IoError(problem);
    }
    H5Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    H5Pset_fapl_mpio(fapl.get(), comm.raw(), MPI_INFO_NULL);
    if (checksums) {
        // The 1.8 file format and later checksum object headers (attributes
        // included) and the other metadata.
        H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_LATEST);
    }
    m_file = H5Fcreate(m_tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get());
    if (m_file < 0) {
        fail("cannot create '" + m_tmp + "'");
    } else if (comm.isRoot()) {
        // Reserve the blocks now: a file system that fills up later (another
        // job) cannot fail HDF5's own writes, whose errors on one rank leave
        // the ranks in different collective calls when the file is closed.
        const std::string problem = reserve(m_tmp, reservedBytes(expectedBytes));
        if (!problem.empty()) {
            fail(problem);
        }
    }
    try {
        agree();
    } catch (const IoError&) {
        closeAndRemove(); // no destructor runs for a constructor that throws
        throw;
    }
}

void ParallelFile::fail(const std::string& what) {
    if (m_failure.empty()) {
        const std::string reason = errorStackText();
        m_failure = what + (reason.empty() ? "" : " (" + reason + ")");
    }
}

void ParallelFile::agree() {
    const int failed = m_failure.empty() ? m_comm.size() : m_comm.rank();
    int first = failed;
    MPI_Allreduce(&failed, &first, 1, MPI_INT, MPI_MIN, m_comm.raw());
    if (first == m_comm.size()) {
        return;
    }
    std::string message = m_failure;
    m_comm.broadcast(message, first);
    m_agreedFailure = true;
    std::string space;
    if (m_comm.isRoot()) {
        const double free = freeBytes(m_tmp);
        if (free >= 0.0 && free < 1024.0 * 1024.0) {
            space = "; the file system is full (" + megabytes(free) + " free)";
        }
    }
    m_comm.broadcast(space);
    throw IoError(m_kind + ": cannot write '" + m_path + "': " + message + space);
}

void ParallelFile::commit() {
    if (H5Fflush(m_file, H5F_SCOPE_GLOBAL) < 0) {
        fail("cannot flush '" + m_tmp + "'");
    }
    agree();
    const herr_t closed = H5Fclose(m_file);
    m_file = -1;
    if (closed < 0) {
        fail("cannot close '" + m_tmp + "'");
    }
    agree();
    std::string problem;
    if (m_comm.isRoot()) {
        trimReservation(m_tmp);
        std::error_code ec;
        std::filesystem::rename(m_tmp, m_path, ec);
        if (ec) {
            problem =
                m_kind + ": cannot rename '" + m_tmp + "' to '" + m_path + "': " + ec.message();
            std::filesystem::remove(m_tmp, ec);
        }
    }
    m_comm.broadcast(problem);
    m_committed = true;
    if (!problem.empty()) {
        throw IoError(problem);
    }
}

void ParallelFile::closeAndRemove() {
    if (m_file >= 0) {
        H5Fclose(m_file); // collective: every rank is here (agreed failure)
        m_file = -1;
    }
    m_comm.barrier();
    if (m_comm.isRoot()) {
        std::error_code ec;
        std::filesystem::remove(m_tmp, ec);
    }
}

ParallelFile::~ParallelFile() {
    // Declared before the file's groups and data sets, this runs after they
    // are closed. Only an agreed failure (or none) has every rank here
    // together; after an exception of one rank's own (a bug, out of memory)
    // the collective close would hang, and the process is about to abort.
    if (!m_committed && (m_agreedFailure || std::uncaught_exceptions() == 0)) {
        closeAndRemove();
    }
}

template <class T>
void writeRows(ParallelFile& file, hid_t group, const char* name, hsize_t totalRows, hsize_t width,
               const RowBlocks& blocks, const std::vector<T>& local) {
    const int rankOfSpace = width == 1 ? 1 : 2;
    const hsize_t dims[2] = {totalRows, width};
    H5Id fileSpace(H5Screate_simple(rankOfSpace, dims, nullptr), H5Sclose);
    H5Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    if (file.checksums() && totalRows > 0) {
        const double rowBytes = static_cast<double>(width) * sizeof(T);
        const auto rows = static_cast<hsize_t>(
            std::clamp(std::floor(kChunkBytes / rowBytes), 1.0, static_cast<double>(totalRows)));
        const hsize_t chunk[2] = {rows, width};
        H5Pset_chunk(dcpl.get(), rankOfSpace, chunk);
        H5Pset_fletcher32(dcpl.get());
    }
    H5Id set(H5Dcreate2(group, name, nativeType<T>(), fileSpace.get(), H5P_DEFAULT, dcpl.get(),
                        H5P_DEFAULT),
             H5Dclose);
    if (!set.valid()) {
        file.fail(std::string("cannot create the data set ") + name);
    }
    file.agree();
    if (totalRows == 0) {
        return; // an empty data set (no particles at all): H5Dwrite rejects empty extents
    }
    const hsize_t mine = blocks.rows() * width;
    H5Id memSpace(H5Screate_simple(1, &mine, nullptr), H5Sclose);
    selectRows(fileSpace.get(), blocks, width);
    if (mine == 0) {
        H5Sselect_none(memSpace.get());
    }
    H5Id dxpl(H5Pcreate(H5P_DATASET_XFER), H5Pclose);
    H5Pset_dxpl_mpio(dxpl.get(), H5FD_MPIO_COLLECTIVE);
    if (H5Dwrite(set.get(), nativeType<T>(), memSpace.get(), fileSpace.get(), dxpl.get(),
                 local.data()) < 0) {
        file.fail(std::string("cannot write the data set ") + name);
    }
    file.agree();
}

template void writeRows(ParallelFile&, hid_t, const char*, hsize_t, hsize_t, const RowBlocks&,
                        const std::vector<int>&);
template void writeRows(ParallelFile&, hid_t, const char*, hsize_t, hsize_t, const RowBlocks&,
                        const std::vector<long long>&);
template void writeRows(ParallelFile&, hid_t, const char*, hsize_t, hsize_t, const RowBlocks&,
                        const std::vector<double>&);

} // namespace cubefsi::hdf5
