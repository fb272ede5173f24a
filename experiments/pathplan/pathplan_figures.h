#pragma once

// The path-planning pictures: V1 (figure 5), one path through the room (figure 1b) and an
// animated dynamic-obstacle episode (the paper's pprl1.gif).

#include <string>

#include "pathplan/pathplan_trials.h"
#include "pathplan/raster_image.h"
#include "vfa/dynamics/room.h"
#include "vfa/rbf_network.h"

namespace vfa::experiments::pathplan {

/// A colour for a value in [0, 1] (dark blue -> green -> yellow, viridis-like).
Rgb ValueColour(double value);

/// V1 in the robot's frame: each pixel is an obstacle centre at that position, the robot at the
/// centre heading up; `extent` metres from the centre to each edge. Obstacles closer than one
/// collision distance are black.
RasterImage RenderV1RobotFrame(const RbfNetwork& v1, const dynamics::Room::Options& room,
                               double extent, int size);

/// V1 over (d, alpha): x = d from -0.5 m to view_range + 0.5 m, y = alpha from -180 deg (bottom)
/// to +180 deg (top).
RasterImage RenderV1DistanceAngle(const RbfNetwork& v1, const dynamics::Room::Options& room,
                                  int width, int height);

/// The room from above with the trial's path; `obstacles` are drawn at the trace's first frame
/// if it has frames, else from `static_obstacles`.
RasterImage RenderPath(const TrialTrace& trace, const std::vector<Eigen::Vector2d>& obstacles,
                       const dynamics::Room::Options& room, double pixels_per_metre);

/// An animation of a frame trace (one frame per cycle, at most max_frames).
/// @throws std::invalid_argument if the trace has no frames.
std::string RenderAnimation(const TrialTrace& trace, const dynamics::Room::Options& room,
                            double pixels_per_metre, int max_frames, int delay_centiseconds);

}  // namespace vfa::experiments::pathplan
