// The version of this build: the project version and the git commit it was
// built from (`git describe --always --dirty` at build time, not at
// configure time, so a rebuild after a commit reports that commit).
#pragma once

namespace cubefsi {

const char* cubefsiVersion();

} // namespace cubefsi
