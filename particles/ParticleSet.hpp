// ParticleSet: the marker particles of ONE cube, as a structure of arrays, so
// that kernels are plain loops over contiguous memory (`auto x = set.x(0);
// for (p...) x[p] += ...`). A particle carries its 64-bit global id (unique for
// the whole run), its body index, position x, reference map X (its initial
// position; never advected and never wrapped by periodicity), volume, the
// previous velocity vPrev (AB2 history) and wrapShift, the sum of the periodic
// translations applied to x so far (x = unwrapped position + wrapShift, so
// X + wrapShift is the reference map seen from the wrapped x, continuous
// across periodic faces), and the left Cauchy-Green tensor B (6 symmetric
// components, the stress order below) with the previous rate dB/dt (AB2
// history), which the velocity-gradient model advances (the reference-map
// model recomputes B every step; a new particle has B = I, rate 0): that is
// the state a restart needs and what migration moves. The deformation gradient F (9, row-major) and
// stress sigma (6: xx yy zz xy yz zx) are work arrays recomputed every step: they stay the same
// length as the set and are permuted and compacted with it, but they are never sent; a particle
// pushed or received starts with F = I, sigma = 0. Every member function is local (no MPI). Indices
// are positions in the set; they change with compact() and sortById(), only ids are stable.
#pragma once

#include "core/base/Types.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace cubefsi {

// One particle by value: the migrated state. For pushing particles and for
// tests; kernels use the arrays of ParticleSet instead.
struct Particle {
    GlobalId id = 0;
    int body = 0;
    Vec3 x = Vec3::Zero();
    Vec3 X = Vec3::Zero();
    Real volume = 0.0;
    Vec3 vPrev = Vec3::Zero();
    Vec3 wrapShift = Vec3::Zero();
    std::array<Real, 6> leftCauchyGreen = {1.0, 1.0, 1.0,
                                           0.0, 0.0, 0.0}; // B, StressComponent order
    std::array<Real, 6> cauchyGreenRatePrev = {};          // dB/dt of the last move
};

// Index of each component in the stress work array (symmetric tensor).
enum StressComponent : int { SigmaXX = 0, SigmaYY, SigmaZZ, SigmaXY, SigmaYZ, SigmaZX };

// The stored component that holds sigma_ab (= sigma_ba), a, b in 0..2.
constexpr int stressIndex(int a, int b) {
    if (a == b) {
        return a;
    }
    const int sum = a + b; // 1: xy, 3: yz, 2: zx
    return sum == 1 ? SigmaXY : sum == 3 ? SigmaYZ : SigmaZX;
}

class ParticleSet {
public:
    // 8-byte words one particle takes in a message: id, body, x[3], X[3],
    // volume, vPrev[3], wrapShift[3], B[6], dB/dt[6]. Doubles travel as their bit patterns in
    // int64 words, so one integer message carries everything and copies are bit-exact.
    static constexpr std::size_t kPackedWords = 27;
    static constexpr int kCauchyGreenComponents = 6;
    static constexpr int kDefGradComponents = 9;
    static constexpr int kStressComponents = 6;
    static constexpr int defGradIndex(int row, int col) { return 3 * row + col; }

    std::size_t size() const { return m_id.size(); }
    bool empty() const { return m_id.empty(); }
    void reserve(std::size_t n);
    void clear();

    void push(const Particle& particle);
    // Appends a copy of particle p of `from` (F and sigma reset like push).
    void append(const ParticleSet& from, std::size_t p);
    Particle particle(std::size_t p) const;

    // Removes every particle whose keep flag is 0; the others keep their
    // relative order. keep.size() must equal size().
    void compact(std::span<const std::uint8_t> keep);
    // Orders all arrays (work arrays included) by increasing id, so the order
    // of a cube's particles does not depend on the partition or on the history
    // of moves. Linear when the set is already sorted.
    void sortById();
    // True when ids are strictly increasing (sorted and without duplicates).
    bool isSortedById() const;

    // Writes particles [begin, end) to out, kPackedWords words each.
    void pack(std::size_t begin, std::size_t end, std::int64_t* out) const;
    void pack(std::size_t p, std::int64_t* out) const { pack(p, p + 1, out); }
    // Appends `count` particles read from in (the layout of pack()).
    void unpack(const std::int64_t* in, std::size_t count);

    std::span<GlobalId> ids() { return m_id; }
    std::span<const GlobalId> ids() const { return m_id; }
    std::span<int> bodies() { return m_body; }
    std::span<const int> bodies() const { return m_body; }
    std::span<Real> x(int axis) { return m_x[idx(axis)]; }
    std::span<const Real> x(int axis) const { return m_x[idx(axis)]; }
    // The reference map X (component `axis`).
    std::span<Real> refMap(int axis) { return m_refMap[idx(axis)]; }
    std::span<const Real> refMap(int axis) const { return m_refMap[idx(axis)]; }
    std::span<Real> volume() { return m_volume; }
    std::span<const Real> volume() const { return m_volume; }
    std::span<Real> vPrev(int axis) { return m_vPrev[idx(axis)]; }
    std::span<const Real> vPrev(int axis) const { return m_vPrev[idx(axis)]; }
    std::span<Real> wrapShift(int axis) { return m_wrapShift[idx(axis)]; }
    std::span<const Real> wrapShift(int axis) const { return m_wrapShift[idx(axis)]; }
    // B component c (StressComponent order) and its rate of the last move.
    std::span<Real> leftCauchyGreen(int component) { return m_cauchyGreen[idx(component)]; }
    std::span<const Real> leftCauchyGreen(int component) const {
        return m_cauchyGreen[idx(component)];
    }
    std::span<Real> cauchyGreenRatePrev(int component) { return m_cauchyGreenRate[idx(component)]; }
    std::span<const Real> cauchyGreenRatePrev(int component) const {
        return m_cauchyGreenRate[idx(component)];
    }
    // Work arrays: F component defGradIndex(row, col), sigma component c.
    std::span<Real> defGrad(int component) { return m_defGrad[idx(component)]; }
    std::span<const Real> defGrad(int component) const { return m_defGrad[idx(component)]; }
    std::span<Real> sigma(int component) { return m_sigma[idx(component)]; }
    std::span<const Real> sigma(int component) const { return m_sigma[idx(component)]; }

    Vec3 position(std::size_t p) const { return Vec3(m_x[0][p], m_x[1][p], m_x[2][p]); }
    void setPosition(std::size_t p, const Vec3& x);

private:
    static std::size_t idx(int i) { return static_cast<std::size_t>(i); }
    // Calls fn on every array, state and work alike, so that push, compact and
    // sortById can never forget one.
    template <class Fn> void forEachArray(Fn&& fn);
    void pushWorkDefaults();

    std::vector<GlobalId> m_id;
    std::vector<int> m_body;
    std::array<std::vector<Real>, 3> m_x;
    std::array<std::vector<Real>, 3> m_refMap;
    std::vector<Real> m_volume;
    std::array<std::vector<Real>, 3> m_vPrev;
    std::array<std::vector<Real>, 3> m_wrapShift;
    std::array<std::vector<Real>, kCauchyGreenComponents> m_cauchyGreen;
    std::array<std::vector<Real>, kCauchyGreenComponents> m_cauchyGreenRate;
    std::array<std::vector<Real>, kDefGradComponents> m_defGrad;
    std::array<std::vector<Real>, kStressComponents> m_sigma;
};

} // namespace cubefsi
