#include "pathplan/pathplan_figures.h"

#include <algorithm>
#include <cmath>

#include "pathplan/v1_training.h"
#include "vfa/assert.h"

namespace vfa::experiments::pathplan {
namespace {

using dynamics::kPi;

const Rgb kWhite{255, 255, 255};
const Rgb kBlack{0, 0, 0};
const Rgb kObstacle{110, 110, 110};
const Rgb kTrail{255, 170, 170};
const Rgb kRobot{220, 30, 30};
const Rgb kGoal{30, 80, 220};
const Rgb kStart{30, 160, 60};

}  // namespace

Rgb ValueColour(double value) {
  // Stops of matplotlib's viridis at 0, 0.25, 0.5, 0.75, 1.
  static const double stops[5][3] = {
      {68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  const double v = std::clamp(std::isfinite(value) ? value : 0.0, 0.0, 1.0) * 4.0;
  const int i = std::min(3, static_cast<int>(v));
  const double t = v - i;
  auto mix = [&](int c) {
    return static_cast<std::uint8_t>(std::lround(stops[i][c] + t * (stops[i + 1][c] - stops[i][c])));
  };
  return {mix(0), mix(1), mix(2)};
}

RasterImage RenderV1RobotFrame(const RbfNetwork& v1, const dynamics::Room::Options& room,
                               double extent, int size) {
  RasterImage image(size, size, kWhite);
  const double radii = 0.5 * (room.robot_diameter + room.obstacle_diameter);
  const double scale = 2.0 * extent / size;  // metres per pixel
  for (int py = 0; py < size; ++py) {
    for (int px = 0; px < size; ++px) {
      // Robot frame: forward = up (-py), left = left (-px).
      const double forward = extent - (py + 0.5) * scale;
      const double left = extent - (px + 0.5) * scale;
      const double gap = std::hypot(forward, left) - radii;
      if (gap < 0.0) {
        image.Set(px, py, kBlack);
        continue;
      }
      const double angle = std::atan2(left, forward);
      const bool perceived = gap <= room.near_range ||
                             (gap <= room.view_range && std::abs(angle) <= room.view_half_angle);
      image.Set(px, py, perceived ? ValueColour(EvaluateV1(v1, gap, angle)) : Rgb{235, 235, 235});
    }
  }
  const double c = 0.5 * size;
  image.FillDisc(c, c, 0.5 * room.robot_diameter / scale, kRobot);
  image.DrawLine(c, c, c, c - 1.0 / scale, 2.0, kWhite);  // heading
  return image;
}

RasterImage RenderV1DistanceAngle(const RbfNetwork& v1, const dynamics::Room::Options& room,
                                  int width, int height) {
  RasterImage image(width, height, kWhite);
  const double d0 = -0.5;
  const double d1 = std::max(room.near_range, room.view_range) + 0.5;
  for (int py = 0; py < height; ++py) {
    const double angle = kPi - 2.0 * kPi * (py + 0.5) / height;
    for (int px = 0; px < width; ++px) {
      const double d = d0 + (d1 - d0) * (px + 0.5) / width;
      image.Set(px, py, ValueColour(EvaluateV1(v1, d, angle)));
    }
  }
  return image;
}

RasterImage RenderPath(const TrialTrace& trace, const std::vector<Eigen::Vector2d>& obstacles,
                       const dynamics::Room::Options& room, double pixels_per_metre) {
  const int size = static_cast<int>(std::ceil(room.room_size * pixels_per_metre));
  RasterImage image(size, size, kWhite);
  auto px = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2d(p.x() * pixels_per_metre, size - p.y() * pixels_per_metre);
  };
  const std::vector<Eigen::Vector2d>& drawn = trace.obstacles.empty() ? obstacles : trace.obstacles[0];
  for (const Eigen::Vector2d& o : drawn) {
    const Eigen::Vector2d q = px(o);
    image.FillDisc(q.x(), q.y(), 0.5 * room.obstacle_diameter * pixels_per_metre, kObstacle);
  }
  const Eigen::Vector2d g = px(trace.goal);
  image.FillDisc(g.x(), g.y(), room.goal_radius * pixels_per_metre, kGoal);
  for (size_t i = 1; i < trace.robot.size(); ++i) {
    const Eigen::Vector2d a = px(trace.robot[i - 1]);
    const Eigen::Vector2d b = px(trace.robot[i]);
    image.DrawLine(a.x(), a.y(), b.x(), b.y(), 2.0, kRobot);
  }
  if (!trace.robot.empty()) {
    const Eigen::Vector2d s = px(trace.robot.front());
    image.FillDisc(s.x(), s.y(), 0.5 * room.robot_diameter * pixels_per_metre, kStart);
    const Eigen::Vector2d e = px(trace.robot.back());
    image.FillDisc(e.x(), e.y(), 0.5 * room.robot_diameter * pixels_per_metre, kRobot);
  }
  image.FillRect(0, 0, size - 1, 0, kBlack);
  image.FillRect(0, size - 1, size - 1, size - 1, kBlack);
  image.FillRect(0, 0, 0, size - 1, kBlack);
  image.FillRect(size - 1, 0, size - 1, size - 1, kBlack);
  return image;
}

std::string RenderAnimation(const TrialTrace& trace, const dynamics::Room::Options& room,
                            double pixels_per_metre, int max_frames, int delay_centiseconds) {
  VFA_THROW_UNLESS(!trace.obstacles.empty() && trace.obstacles.size() == trace.robot.size(),
                   "RenderAnimation(): the trace has no frames (or robot and obstacle frames "
                   "differ in number)");
  const int size = static_cast<int>(std::ceil(room.room_size * pixels_per_metre));
  GifAnimation gif(size, size, {kWhite, kBlack, kObstacle, kTrail, kRobot, kGoal, kStart});
  auto px = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2d(p.x() * pixels_per_metre, size - p.y() * pixels_per_metre);
  };
  const int frames = std::min<int>(max_frames, static_cast<int>(trace.robot.size()));
  for (int f = 0; f < frames; ++f) {
    RasterImage image(size, size, kWhite);
    const Eigen::Vector2d g = px(trace.goal);
    image.FillDisc(g.x(), g.y(), room.goal_radius * pixels_per_metre, kGoal);
    for (int i = 1; i <= f; ++i) {
      const Eigen::Vector2d a = px(trace.robot[static_cast<size_t>(i - 1)]);
      const Eigen::Vector2d b = px(trace.robot[static_cast<size_t>(i)]);
      image.DrawLine(a.x(), a.y(), b.x(), b.y(), 2.0, kTrail);
    }
    for (const Eigen::Vector2d& o : trace.obstacles[static_cast<size_t>(f)]) {
      const Eigen::Vector2d q = px(o);
      image.FillDisc(q.x(), q.y(), 0.5 * room.obstacle_diameter * pixels_per_metre, kObstacle);
    }
    const Eigen::Vector2d s = px(trace.robot.front());
    image.FillDisc(s.x(), s.y(), 2.0, kStart);
    const Eigen::Vector2d r = px(trace.robot[static_cast<size_t>(f)]);
    image.FillDisc(r.x(), r.y(), 0.5 * room.robot_diameter * pixels_per_metre, kRobot);
    image.FillRect(0, 0, size - 1, 0, kBlack);
    image.FillRect(0, size - 1, size - 1, size - 1, kBlack);
    image.FillRect(0, 0, 0, size - 1, kBlack);
    image.FillRect(size - 1, 0, size - 1, size - 1, kBlack);
    // Hold the last frame longer so the ending is visible.
    gif.AddFrame(image, f + 1 == frames ? 4 * delay_centiseconds : delay_centiseconds);
  }
  return gif.Encode();
}

}  // namespace vfa::experiments::pathplan
