// The training page's files (web/), embedded at build time by cmake/EmbedFiles.cmake.
#pragma once

#include <span>
#include <string_view>

namespace fido::serve {

struct WebAsset {
  std::string_view name;  // file name in web/, e.g. "index.html"
  std::string_view content_type;
  std::string_view body;
};

std::span<const WebAsset> web_assets();

}  // namespace fido::serve
