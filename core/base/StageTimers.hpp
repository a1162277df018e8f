// StageTimers: the wall seconds of each named stage of a pipeline, timed by
// the one call that runs the stage (no start/stop pairs at the call sites).
// Stages are identified by a small enum the owner defines, whose values index
// `names`. Local: reduce over ranks in the caller.
#pragma once

#include "core/base/Timer.hpp"

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace cubefsi {

template <class StageId> class StageTimers {
public:
    explicit StageTimers(std::vector<std::string> names)
        : m_names(std::move(names)), m_timers(m_names.size()) {}

    // Runs fn() as `stage` and adds its wall time (also when fn throws).
    template <class Fn> decltype(auto) run(StageId stage, Fn&& fn) {
        const ScopedTimer timed(m_timers[index(stage)]);
        return fn();
    }

    const std::string& name(StageId stage) const { return m_names[index(stage)]; }
    double seconds(StageId stage) const { return m_timers[index(stage)].seconds(); }

private:
    static std::size_t index(StageId stage) { return static_cast<std::size_t>(stage); }

    std::vector<std::string> m_names;
    std::vector<Timer> m_timers;
};

} // namespace cubefsi
