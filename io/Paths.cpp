#include "io/Paths.hpp"

namespace cubefsi {

std::filesystem::path nearestExistingPath(const std::filesystem::path& path,
                                          std::error_code& error) {
    error.clear();
    std::filesystem::path at = path;
    while (!at.empty() && !std::filesystem::exists(at, error)) {
        if (error) {
            return at;
        }
        at = at.parent_path();
    }
    return at.empty() ? std::filesystem::path(".") : at;
}

} // namespace cubefsi
