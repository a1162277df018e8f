// Small text files that index the output (snapshots.csv, the .xmf files):
// written whole to `path.tmp` and renamed, so a reader never sees half a file
// and a full disk leaves the previous version in place.
#pragma once

#include <string>

namespace cubefsi {

// Replaces `path` with `text`; returns "" or what went wrong (with the
// system's reason, e.g. "No space left on device").
std::string replaceTextFile(const std::string& path, const std::string& text);

} // namespace cubefsi
