#include "terminal_qr.h"

#include <qrencode.h>

#include <memory>

namespace fido::cli {

std::string terminal_qr(const std::string& text) {
  std::unique_ptr<QRcode, decltype(&QRcode_free)> code(
      QRcode_encodeString(text.c_str(), 0, QR_ECLEVEL_L, QR_MODE_8, 1), &QRcode_free);
  if (!code) return {};
  const int n = code->width;
  constexpr int kQuiet = 2;  // modules of margin
  // A module is "ink" when it is dark in the code; on a dark terminal, ink is drawn as a space
  // and light modules as blocks, so the picture has dark modules on a light field.
  auto light = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= n || y >= n) return true;
    return (code->data[y * n + x] & 1) == 0;
  };
  std::string out;
  for (int y = -kQuiet; y < n + kQuiet; y += 2) {
    for (int x = -kQuiet; x < n + kQuiet; ++x) {
      const bool top = light(x, y), bottom = light(x, y + 1);
      if (top && bottom) out += "\u2588";        // full block
      else if (top) out += "\u2580";             // upper half
      else if (bottom) out += "\u2584";          // lower half
      else out += ' ';
    }
    out += '\n';
  }
  return out;
}

}  // namespace fido::cli
