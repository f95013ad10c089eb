// Progress and cancellation for long core operations (DESIGN.md section 3).
// Core checks the stop token at coarse steps; the UI maps the fraction onto a QPromise and the
// CLI onto a terminal line. A default-constructed Progress reports nowhere and never stops.
#pragma once

#include <functional>
#include <stop_token>
#include <string_view>

#include "base/error.h"

namespace lithoscan {

class Progress {
public:
    using Callback = std::function<void(double fraction, std::string_view stage)>;

    Progress() = default;
    explicit Progress(Callback onFraction, std::stop_token stop = {})
        : onFraction_(std::move(onFraction)), stop_(std::move(stop)) {}

    // Reports a fraction in [0, 1] of the whole job, with the name of the current stage.
    void report(double fraction, std::string_view stage = {}) const {
        if (onFraction_) onFraction_(fraction, stage);
    }
    bool cancelled() const noexcept { return stop_.stop_requested(); }
    // Throws Cancelled when a stop was requested: call it between coarse steps.
    void throwIfCancelled() const {
        if (cancelled()) throw Cancelled();
    }
    const std::stop_token& stopToken() const noexcept { return stop_; }

    // A view of [begin, end] of this progress, for a sub-step that reports its own 0..1.
    Progress sub(double begin, double end) const {
        if (!onFraction_) return Progress({}, stop_);
        auto parent = onFraction_;
        return Progress([parent, begin, end](double f, std::string_view s) { parent(begin + (end - begin) * f, s); },
                        stop_);
    }

private:
    Callback onFraction_;
    std::stop_token stop_;
};

}  // namespace lithoscan
