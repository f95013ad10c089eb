// A scripted Transport for client tests: records what the client writes, lets the test (or a
// `device` callback that sees every write) queue what the client will read, and can hang up.
#pragma once

#include <deque>
#include <functional>
#include <string>

#include "acquisition/transport.h"

namespace lithoscan::test {

class FakeTransport final : public acq::Transport {
public:
    std::string written;                                  // everything the client wrote
    std::function<void(FakeTransport&, std::string_view)> device;  // reacts to each write
    std::function<void(FakeTransport&)> idle;  // called by a read that finds nothing (lets time pass)
    bool hungUp = false;
    int reads = 0;

    void push(std::string_view s) { pending_.insert(pending_.end(), s.begin(), s.end()); }

    acq::IoResult read(std::span<std::uint8_t> buffer, std::chrono::milliseconds) override {
        ++reads;
        if (pending_.empty() && idle && !hungUp) idle(*this);
        if (pending_.empty()) {
            if (hungUp) return {acq::IoStatus::Disconnected, 0, "the other end hung up"};
            return {acq::IoStatus::Timeout, 0, {}};
        }
        std::size_t n = 0;
        while (n < buffer.size() && !pending_.empty()) {
            buffer[n++] = static_cast<std::uint8_t>(pending_.front());
            pending_.pop_front();
        }
        return {acq::IoStatus::Ok, n, {}};
    }
    acq::IoResult write(std::span<const std::uint8_t> data, std::chrono::milliseconds) override {
        if (hungUp) return {acq::IoStatus::Disconnected, 0, "the other end hung up"};
        const std::string_view s(reinterpret_cast<const char*>(data.data()), data.size());
        written += s;
        if (device) device(*this, s);
        return {acq::IoStatus::Ok, data.size(), {}};
    }
    void close() override { hungUp = true; }
    bool isOpen() const override { return !hungUp; }
    std::string description() const override { return "fake"; }
    void discardInput() override { pending_.clear(); }

private:
    std::deque<char> pending_;
};

}  // namespace lithoscan::test
