// STREAM-triad probe (one core): a[i] = b[i] + s c[i] over arrays far larger
// than the caches; prints the best bandwidth in GB/s (24 bytes per element:
// two reads and one write; write-allocate traffic not counted, as STREAM).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

int main() {
    const std::size_t n = 1 << 25; // 3 x 256 MiB
    std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
    double best = 1e30;
    for (int rep = 0; rep < 10; ++rep) {
        const auto t0 = std::chrono::steady_clock::now();
        const double s = 3.0 + rep;
        for (std::size_t i = 0; i < n; ++i) {
            a[i] = b[i] + s * c[i];
        }
        const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        best = std::min(best, t);
    }
    std::printf("%.3f %.6f\n", 24.0 * static_cast<double>(n) / best / 1e9, a[n / 2]);
    return 0;
}
