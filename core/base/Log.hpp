// Log: rank-0 printing for progress and reports, and per-rank error output.
// Local (no collectives): rootOut() prints only where comm.rank() == 0.
#pragma once

#include <iostream>
#include <ostream>

namespace cubefsi {

class Comm;

// A stream that discards everything (for non-root ranks).
std::ostream& nullStream();

// std::cout on rank 0, a discarding stream elsewhere.
std::ostream& rootOut(const Comm& comm);

} // namespace cubefsi
