#pragma once

// The even grid of turns the planner's lookahead and the trial checks try.

namespace vfa::experiments {

/// Turn i of `count` on an even grid over [-max_turn, max_turn], endpoints included (0 if
/// count is 1).
inline double GridTurn(double max_turn, int i, int count) {
  return count == 1 ? 0.0 : -max_turn + 2.0 * max_turn * i / (count - 1);
}

}  // namespace vfa::experiments
