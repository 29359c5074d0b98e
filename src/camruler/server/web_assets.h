// The web app's static files (src/camruler/server/web/), compiled into the program at build time.
// The server answers GET requests only from this table, by exact name: no request path ever
// reaches the file system.
//
//   if (const WebAsset* asset = find_web_asset("/app.js")) send(asset->content_type, asset->body);
#pragma once

#include <cstddef>
#include <span>
#include <string_view>

namespace camruler::server {

struct WebAsset {
  std::string_view path;          // "/index.html", "/app.js", ...
  std::string_view content_type;  // MIME type with charset for text
  std::string_view body;
};

std::span<const WebAsset> web_assets();
// "/" is the page itself (/index.html); anything not in the table gives nullptr.
const WebAsset* find_web_asset(std::string_view path);

}  // namespace camruler::server
