#include "io/TextFile.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace cubefsi {

std::string replaceTextFile(const std::string& path, const std::string& text) {
    const std::string tmp = path + ".tmp";
    std::FILE* out = std::fopen(tmp.c_str(), "wb");
    if (out == nullptr) {
        return "cannot create '" + tmp + "': " + std::strerror(errno);
    }
    const bool written = std::fwrite(text.data(), 1, text.size(), out) == text.size();
    const int writeError = errno;
    const bool closed = std::fclose(out) == 0; // the data reach the file system here at the latest
    const int closeError = errno;
    std::error_code ec;
    if (!written || !closed) {
        std::filesystem::remove(tmp, ec);
        return "cannot write '" + path + "': " + std::strerror(!written ? writeError : closeError);
    }
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::filesystem::remove(tmp, ec);
        return "cannot rename '" + tmp + "' to '" + path + "': " + ec.message();
    }
    return "";
}

} // namespace cubefsi
