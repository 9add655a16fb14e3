// A one-line progress bar for a terminal: "[#########-----------]  123/400 runs  0:42".
#pragma once

#include <chrono>
#include <cstddef>
#include <iosfwd>

namespace fido::cli {

class ProgressBar {
 public:
  explicit ProgressBar(std::ostream& out);
  // Redraws the line when the shown figure changes (at most about 10 times a second).
  void update(std::size_t done, std::size_t total);
  // Ends the line, so that what follows starts on a fresh one.
  void finish();

 private:
  void draw(std::size_t done, std::size_t total);

  std::ostream& out_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  bool drawn_ = false;
};

}  // namespace fido::cli
