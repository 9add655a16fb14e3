#include "progress_bar.h"

#include <ostream>
#include <string>

namespace fido::cli {
namespace {

constexpr std::size_t kBarWidth = 30;  // characters between the brackets

}  // namespace

ProgressBar::ProgressBar(std::ostream& out)
    : out_(out), start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

void ProgressBar::update(std::size_t done, std::size_t total) {
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && done < total && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  draw(done, total);
}

void ProgressBar::draw(std::size_t done, std::size_t total) {
  const std::size_t filled = total == 0 ? kBarWidth : done * kBarWidth / total;
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(
                           std::chrono::steady_clock::now() - start_)
                           .count();
  const std::string secs = std::to_string(seconds % 60);
  out_ << "\r[" << std::string(filled, '#') << std::string(kBarWidth - filled, '-') << "] "
       << done << '/' << total << " runs  " << seconds / 60 << ':'
       << (secs.size() < 2 ? "0" : "") << secs << std::flush;
  drawn_ = true;
}

void ProgressBar::finish() {
  if (drawn_) out_ << '\n' << std::flush;
  drawn_ = false;
}

}  // namespace fido::cli
