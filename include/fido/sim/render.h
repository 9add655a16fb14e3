// Renders the world to an SVG document (text): the line, the trail, the target, the beacon, the
// ball and the robot with its heading, body filled with the LED's colour. For web pages, reports
// and debugging; no graphics library is needed.
#pragma once

#include <string>

#include "fido/sim/geometry.h"
#include "fido/sim/world.h"

namespace fido::sim {

struct RenderOptions {
  int width = 800;            // output px
  int height = 600;           // output px
  double scale = 0.5;         // output px per world px
  Vec2 center;                // world point at the picture's centre
  bool follow_robot = false;  // centre on the robot instead of `center`
};

// A complete SVG document. Elements carry ids: "line", "trail", "target", "beacon", "ball",
// "robot" (a group with "robot-body", "robot-heading" and "led"); absent objects are omitted.
std::string render_svg(const World& world, const RenderOptions& options = {});

}  // namespace fido::sim
