// --threads N of the commands that run in worker threads: a oneTBB limit for the command's
// lifetime (nothing when N is 0: all cores).
#pragma once

#include <cstddef>
#include <memory>

#include <tbb/global_control.h>

namespace lithoscan::cli {

inline std::unique_ptr<tbb::global_control> limitThreads(int threads) {
    if (threads <= 0) return nullptr;
    return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
}

}  // namespace lithoscan::cli
