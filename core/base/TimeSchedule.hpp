// TimeSchedule: "every T of simulated time" (checkpoints, snapshots). due(t)
// is true once per multiple of T that t has reached (a step that jumps over
// several multiples fires once); a schedule started at t0 (a restart, or the
// time of the last event) first fires at the next multiple after t0.
#pragma once

#include <cmath>

namespace cubefsi {

class TimeSchedule {
public:
    TimeSchedule(double every, double startTime) : m_every(every) {
        m_next = every > 0.0 ? (std::floor(startTime / every + 1e-9) + 1.0) * every : 0.0;
    }
    bool enabled() const { return m_every > 0.0; }
    bool due(double time) {
        if (!enabled() || time < m_next * (1.0 - 1e-12)) {
            return false;
        }
        while (m_next <= time * (1.0 + 1e-12)) {
            m_next += m_every;
        }
        return true;
    }

private:
    double m_every;
    double m_next;
};

} // namespace cubefsi
