// ExactSum: an exact (Kulisch-style) accumulator of doubles. Every finite
// double is an integer multiple of 2^-1074; add() splits it into 32-bit
// digits of a fixed-point number that covers the whole double range, held in
// int64 limbs so that a carry is only propagated when normalise() is called.
// The value is therefore independent of the order of the additions, and two
// accumulators combine by adding their limbs: an MPI_SUM over ranks of the
// limb array (integer addition is associative) gives the same bits for any
// rank count and any reduction tree, with a message of a fixed ~0.6 KB
// instead of one double per cube.
//
// toDouble() converts the exact value deterministically (the same exact value
// always gives the same double, within one ulp of it). A NaN or infinity
// added anywhere makes the result NaN.
#pragma once

#include <array>
#include <cstdint>

namespace cubefsi {

class ExactSum {
public:
    static constexpr int kDigitBits = 32;
    // Bit 0 is 2^-1074; doubles reach 2^1024; two more digits hold carries of
    // up to 2^64 additions of the largest double.
    static constexpr int kLimbs = (1074 + 1024) / kDigitBits + 3;
    // limbs()[kLimbs] counts non-finite inputs.
    using Limbs = std::array<std::int64_t, kLimbs + 1>;

    void add(double value);
    // Carries into the next digit so that every limb but the last lies in
    // [0, 2^32): afterwards up to 2^31 further add() calls, or a sum over up
    // to 2^31 normalised accumulators, cannot overflow a limb.
    void normalise();
    double toDouble() const;

    Limbs& limbs() { return m_limbs; }
    const Limbs& limbs() const { return m_limbs; }

private:
    Limbs m_limbs{};
};

} // namespace cubefsi
