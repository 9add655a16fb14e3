#include "fido/sim/render.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "fido/sim/simulator.h"

namespace fido::sim {
namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

World full_world() {
  Simulator sim({}, 3);
  World& w = sim.world();
  w.target = {{200.0, 100.0}, 60.0, true};
  w.beacon = {{-150.0, 80.0}, 1.0, 50.0, true};
  w.line = {{0.0, -50.0}, 0.2, true};
  w.ball = {{60.0, -120.0}, 20.0, true};
  w.outputs.led = {1.0, 0.0, 0.5};
  const std::vector<double> arc{0.5, 1.0};
  for (int i = 0; i < 20; ++i) sim.step(arc);
  return sim.world();
}

TEST(RenderSvg, ContainsEveryElement) {
  const std::string svg = render_svg(full_world());
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos);
  EXPECT_EQ(svg.substr(svg.size() - 7), "</svg>\n");
  for (const char* id : {"line", "trail", "target", "beacon", "ball", "robot", "robot-body",
                         "robot-heading", "led"}) {
    EXPECT_EQ(count(svg, std::string("id=\"") + id + "\""), 1u) << id;
  }
  EXPECT_NE(svg.find("fill=\"rgb(255,0,128)\""), std::string::npos);  // the LED's colour
  EXPECT_NE(svg.find("rotate("), std::string::npos);                 // the heading
}

TEST(RenderSvg, IsWellFormedIsh) {
  const std::string svg = render_svg(full_world());
  EXPECT_EQ(count(svg, "<"), count(svg, ">"));
  EXPECT_EQ(count(svg, "<g "), count(svg, "</g>"));
  EXPECT_EQ(count(svg, "<svg"), count(svg, "</svg>"));
  EXPECT_EQ(count(svg, "\"") % 2, 0u);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  // The trail has one point per step (20), each "x,y".
  const std::size_t start = svg.find("points=\"", svg.find("id=\"trail\"")) + 8;
  const std::string points = svg.substr(start, svg.find('"', start) - start);
  EXPECT_EQ(count(points, ","), 20u);
}

TEST(RenderSvg, OmitsAbsentObjects) {
  const std::string svg = render_svg(World{});
  for (const char* id : {"line", "trail", "target", "beacon", "ball"}) {
    EXPECT_EQ(svg.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
  }
  EXPECT_NE(svg.find("id=\"robot\""), std::string::npos);
}

TEST(RenderSvg, MapsWorldToPicture) {
  // Default view: 800×600, scale 0.5, centre at the origin; the world's y points up.
  World w;
  w.robot.position = {100.0, 100.0};
  EXPECT_NE(render_svg(w).find("translate(450.00,250.00)"), std::string::npos);
  RenderOptions follow;
  follow.follow_robot = true;
  EXPECT_NE(render_svg(w, follow).find("translate(400.00,300.00)"), std::string::npos);
}

TEST(World, TrailKeepsTheNewestPositions) {
  World w;
  w.trail_capacity = 3;
  for (int i = 0; i < 5; ++i) {
    w.robot.position = {static_cast<double>(i), 0.0};
    w.record_trail();
  }
  ASSERT_EQ(w.trail.size(), 3u);
  EXPECT_EQ(w.trail.front().x, 2.0);
  EXPECT_EQ(w.trail.back().x, 4.0);
}

}  // namespace
}  // namespace fido::sim
