#pragma once

// DIR/patterns.csv of `vfa autoland`: every labelled backward-exploration pattern (and failure
// pattern) in SI units, the value function's input. Written by autoland, read by
// `vfa compare-fitters --set problem=patterns` and `vfa compare-argmax`.

#include <string>

#include <Eigen/Core>

#include "vfa/backward_exploration.h"
#include "vfa/types.h"

namespace vfa::experiments {

/// The header row: d_x_m,d_h_m,alpha_rad,v_x_mps,v_h_mps,value,steps,trajectory.
const char* PatternsCsvHeader();

/// The CSV text: the header, then one row per pattern (17 significant digits, so a round trip
/// is exact). Failure patterns carry steps = trajectory = -1.
/// @throws std::invalid_argument if the sizes of `patterns`' members disagree or the state
/// size is not 5.
std::string PatternsCsv(const LabelledPatterns& patterns);

/// Parses PatternsCsv's text. `source` names the file in messages.
/// @throws std::runtime_error "PatternsFromCsv(): <source>: line L: <problem>" on an empty file,
/// a header other than PatternsCsvHeader(), a row with the wrong number of fields, a field that is
/// not a number, a non-finite state or value, or steps / trajectory that are not integers.
LabelledPatterns PatternsFromCsv(const std::string& text, const std::string& source);

/// Reads a patterns file. @throws std::runtime_error naming the path if it is missing or
/// unreadable, or as PatternsFromCsv.
LabelledPatterns ReadPatternsCsv(const std::string& path);

/// The box the value function's input scaling maps to [0, 1]^d (RbfNetwork::set_input_scaling):
/// the points' bounding box widened by 1% of its extent on each side (at least 1e-6, so a
/// constant coordinate does not give a zero width). autoland's value fit and compare-fitters'
/// patterns problem both use it. @throws std::invalid_argument if `points` has no column.
Box PatternScalingBox(const Eigen::MatrixXd& points);

}  // namespace vfa::experiments
