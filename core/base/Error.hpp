// Error types and the process exit codes they map to. Every failure a user can
// cause or meet is one of these, so main() can print one message and exit with
// a documented status: 0 ok, 2 bad input, 3 numerical failure, 4 I/O failure.
#pragma once

#include <stdexcept>
#include <string>

namespace cubefsi {

enum ExitCode : int {
    ExitOk = 0,
    ExitInternal = 1,
    ExitBadInput = 2,
    ExitNumerical = 3,
    ExitIo = 4
};

class Error : public std::runtime_error {
public:
    Error(const std::string& what, ExitCode code) : std::runtime_error(what), m_code(code) {}
    ExitCode code() const { return m_code; }

private:
    ExitCode m_code;
};

// Invalid case file, command line or mesh: the user must change the input.
class InputError : public Error {
public:
    explicit InputError(const std::string& what) : Error(what, ExitBadInput) {}
};

// NaN, CFL violation, solver divergence: the run cannot continue.
class NumericalError : public Error {
public:
    explicit NumericalError(const std::string& what) : Error(what, ExitNumerical) {}
};

// Unreadable, truncated or incompatible files.
class IoError : public Error {
public:
    explicit IoError(const std::string& what) : Error(what, ExitIo) {}
};

// Broken internal invariant (a bug in cubefsi, not in the input).
class InternalError : public Error {
public:
    explicit InternalError(const std::string& what) : Error(what, ExitInternal) {}
};

} // namespace cubefsi
