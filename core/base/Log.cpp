#include "Log.hpp"

#include "Comm.hpp"

#include <streambuf>

namespace cubefsi {

namespace {
class NullBuffer : public std::streambuf {
protected:
    int overflow(int c) override { return c; }
};
} // namespace

std::ostream& nullStream() {
    static NullBuffer buffer;
    static std::ostream stream(&buffer);
    return stream;
}

std::ostream& rootOut(const Comm& comm) {
    return comm.isRoot() ? std::cout : nullStream();
}

} // namespace cubefsi
