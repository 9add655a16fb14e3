#include "fido/sim/render.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace fido::sim {
namespace {

// Appends SVG text; numbers are written with std::to_chars, independent of the global locale.
class SvgWriter {
 public:
  SvgWriter& operator<<(std::string_view text) {
    out_ += text;
    return *this;
  }
  SvgWriter& operator<<(double value) {
    if (!std::isfinite(value)) value = 0.0;
    char buffer[32];
    const auto result =
        std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, 2);
    out_.append(buffer, result.ptr);
    return *this;
  }
  SvgWriter& operator<<(int value) {
    char buffer[16];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    out_.append(buffer, result.ptr);
    return *this;
  }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

// World (y up) to picture (y down) coordinates.
struct View {
  Vec2 center;
  double scale;
  double width, height;
  Vec2 operator()(Vec2 p) const {
    return {0.5 * width + (p.x - center.x) * scale, 0.5 * height - (p.y - center.y) * scale};
  }
};

int channel(double c) { return static_cast<int>(std::lround(255.0 * std::clamp(c, 0.0, 1.0))); }

void write_line(SvgWriter& svg, const View& view, const Line& line) {
  // Long enough to cross the picture from any point of it.
  const double reach = (view.width + view.height) / view.scale +
                       norm(line.point - view.center);
  const Vec2 a = view(line.point - reach * unit(line.direction));
  const Vec2 b = view(line.point + reach * unit(line.direction));
  svg << "<line id=\"line\" x1=\"" << a.x << "\" y1=\"" << a.y << "\" x2=\"" << b.x << "\" y2=\""
      << b.y << "\" stroke=\"#222\" stroke-width=\"4\"/>\n";
}

void write_trail(SvgWriter& svg, const View& view, const std::vector<Vec2>& trail) {
  svg << "<polyline id=\"trail\" fill=\"none\" stroke=\"#8ab\" stroke-width=\"2\" points=\"";
  for (std::size_t i = 0; i < trail.size(); ++i) {
    const Vec2 p = view(trail[i]);
    if (i > 0) svg << " ";
    svg << p.x << "," << p.y;
  }
  svg << "\"/>\n";
}

void write_circle(SvgWriter& svg, std::string_view id, Vec2 centre, double radius,
                  std::string_view style) {
  svg << "<circle id=\"" << id << "\" cx=\"" << centre.x << "\" cy=\"" << centre.y << "\" r=\""
      << radius << "\" " << style << "/>\n";
}

void write_robot(SvgWriter& svg, const View& view, const World& world) {
  constexpr double kHalfSize = 40.0;  // world px: the body is an 80 px square, like the wheelbase
  const Vec2 c = view(world.robot.position);
  const double degrees = -world.robot.heading * 180.0 / kPi;  // picture y points down
  const double h = kHalfSize * view.scale;
  const Rgb& led = world.outputs.led;
  svg << "<g id=\"robot\" transform=\"translate(" << c.x << "," << c.y << ") rotate(" << degrees
      << ")\">\n";
  svg << "<rect id=\"robot-body\" x=\"" << -h << "\" y=\"" << -h << "\" width=\"" << 2 * h
      << "\" height=\"" << 2 * h << "\" fill=\"#333\"/>\n";
  svg << "<line id=\"robot-heading\" x1=\"0\" y1=\"0\" x2=\"" << 1.5 * h
      << "\" y2=\"0\" stroke=\"#f80\" stroke-width=\"3\"/>\n";
  svg << "<circle id=\"led\" cx=\"0\" cy=\"0\" r=\"" << 0.5 * h << "\" fill=\"rgb("
      << channel(led.r) << "," << channel(led.g) << "," << channel(led.b) << ")\"/>\n";
  svg << "</g>\n";
}

}  // namespace

std::string render_svg(const World& world, const RenderOptions& options) {
  const View view{options.follow_robot ? world.robot.position : options.center, options.scale,
                  static_cast<double>(options.width), static_cast<double>(options.height)};
  SvgWriter svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << options.width << "\" height=\""
      << options.height << "\" viewBox=\"0 0 " << options.width << " " << options.height
      << "\">\n";
  svg << "<rect width=\"100%\" height=\"100%\" fill=\"#f4f4ee\"/>\n";
  if (world.line.present) write_line(svg, view, world.line);
  if (!world.trail.empty()) write_trail(svg, view, world.trail);
  if (world.target.present) {
    write_circle(svg, "target", view(world.target.position), world.target.radius * view.scale,
                 "fill=\"none\" stroke=\"#2a2\" stroke-width=\"2\" stroke-dasharray=\"6 4\"");
  }
  if (world.beacon.present) {
    write_circle(svg, "beacon", view(world.beacon.position), 8.0, "fill=\"#d22\"");
  }
  if (world.ball.present) {
    write_circle(svg, "ball", view(world.ball.position), world.ball.radius * view.scale,
                 "fill=\"#e90\"");
  }
  write_robot(svg, view, world);
  svg << "</svg>\n";
  return svg.take();
}

}  // namespace fido::sim
