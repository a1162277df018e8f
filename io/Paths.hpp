// Paths: questions about file-system paths that the output code asks before
// it creates anything.
#pragma once

#include <filesystem>
#include <system_error>

namespace cubefsi {

// `path` itself when it exists, else its nearest existing ancestor, else "."
// (a relative path none of whose parts exists yet): the directory whose file
// system and permissions decide whether `path` can be created. The walk stops
// where the existence test itself fails (e.g. a parent that cannot be
// searched); `error` then holds why, and the path returned is that one.
std::filesystem::path nearestExistingPath(const std::filesystem::path& path,
                                          std::error_code& error);

} // namespace cubefsi
