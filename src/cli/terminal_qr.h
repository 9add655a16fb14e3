// A QR code drawn with Unicode half blocks, for phones to scan a URL off a terminal.
#pragma once

#include <string>

namespace fido::cli {

// The lines of a QR code of `text` (dark modules drawn light-on-dark so that it scans on the usual
// dark terminal), with the quiet zone; empty when the text cannot be encoded.
std::string terminal_qr(const std::string& text);

}  // namespace fido::cli
