// Timer: wall-clock stopwatch (MPI_Wtime) that accumulates over start/stop
// pairs. Local; reduce across ranks in the caller.
#pragma once

#include <mpi.h>

namespace cubefsi {

class Timer {
public:
    void start() { m_started = MPI_Wtime(); }
    void stop() { m_total += MPI_Wtime() - m_started; }
    double seconds() const { return m_total; }
    void reset() { m_total = 0.0; }

private:
    double m_started = 0.0;
    double m_total = 0.0;
};

// Times the enclosing scope into a Timer.
class ScopedTimer {
public:
    explicit ScopedTimer(Timer& timer) : m_timer(timer) { m_timer.start(); }
    ScopedTimer(const ScopedTimer&) = delete;
    ScopedTimer& operator=(const ScopedTimer&) = delete;
    ~ScopedTimer() { m_timer.stop(); }

private:
    Timer& m_timer;
};

} // namespace cubefsi
