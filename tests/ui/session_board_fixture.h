// A sampled synthetic board (tests/unit/processing/board_fixture.h) of tools well apart, as
// the GUI's controllers take it: a pipeline::SessionBoard over its points. Shared by the Qt
// Tests of the grouping model and the processing queue.
// oneTBB (board_fixture.h) names a member emit(): include this before Qt, whose emit is a macro.
#pragma once

#include <memory>

#include "pipeline/session_job.h"
#include "unit/processing/board_fixture.h"

namespace lithoscan::test {

// `artifacts` tools of board seed `seed` (maxLength 0: each type's natural length), sampled at
// 0.5 mm, with coarse ground-truth meshes (the tests are about the GUI's logic).
inline SampledBoard sampledToolBoard(int artifacts, std::uint64_t seed, double maxLength = 0) {
    synth::BoardOptions bo;
    bo.artifacts = artifacts;
    bo.seed = seed;
    bo.maxLength = maxLength;
    bo.targetEdge = 1.0;
    return sampleBoard(bo, 0.5);
}

inline std::shared_ptr<const pipeline::SessionBoard> sessionBoardOf(const SampledBoard& board) {
    auto s = std::make_shared<pipeline::SessionBoard>();
    s->points = board.points.clone();
    return s;
}

}  // namespace lithoscan::test
