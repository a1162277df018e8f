// StagePipeline: the stages of a step as data, built once and run in one
// loop, each stage timed by the loop that runs it. A stage has a stable id
// (for timing.json and scripts: never display text), a label for people
// and the call. Rebuilding the objects the calls refer to (a rebalance)
// rebuilds the pipeline; adopt() keeps the times. Local timers: reduce over
// ranks in the caller.
#pragma once

#include "core/base/Error.hpp"
#include "core/base/Timer.hpp"

#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace cubefsi {

template <class... Args> class StagePipeline {
public:
    struct Stage {
        std::string id;
        std::string label;
        std::function<void(Args...)> run;
    };

    void add(Stage stage) {
        for (const Stage& s : m_stages) {
            if (s.id == stage.id) {
                throw InternalError("StagePipeline: stage id '" + stage.id + "' added twice");
            }
        }
        m_stages.push_back(std::move(stage));
        m_timers.emplace_back();
    }

    // Every stage in order; a stage that throws ends the run (its time counts).
    void run(Args... args) {
        for (std::size_t i = 0; i < m_stages.size(); ++i) {
            const ScopedTimer timed(m_timers[i]);
            m_stages[i].run(args...);
        }
    }

    // Takes over the times of `before`, which must have had the same stages.
    void adopt(const StagePipeline& before) {
        if (before.m_stages.size() != m_stages.size()) {
            throw InternalError("StagePipeline::adopt: the rebuilt pipeline has other stages");
        }
        for (std::size_t i = 0; i < m_stages.size(); ++i) {
            if (before.m_stages[i].id != m_stages[i].id) {
                throw InternalError("StagePipeline::adopt: stage '" + m_stages[i].id + "' was '" +
                                    before.m_stages[i].id + "'");
            }
        }
        m_timers = before.m_timers;
    }

    std::size_t size() const { return m_stages.size(); }
    const Stage& stage(std::size_t i) const { return m_stages[i]; }
    double seconds(std::size_t i) const { return m_timers[i].seconds(); }

private:
    std::vector<Stage> m_stages;
    std::vector<Timer> m_timers;
};

} // namespace cubefsi
