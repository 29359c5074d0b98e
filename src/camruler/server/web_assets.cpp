#include "camruler/server/web_assets.h"

namespace camruler::server {
namespace detail {
extern const WebAsset kEmbeddedAssets[];
extern const std::size_t kEmbeddedAssetCount;
}  // namespace detail

std::span<const WebAsset> web_assets() {
  return {detail::kEmbeddedAssets, detail::kEmbeddedAssetCount};
}

const WebAsset* find_web_asset(std::string_view path) {
  if (path == "/") path = "/index.html";
  for (const WebAsset& asset : web_assets())
    if (asset.path == path) return &asset;
  return nullptr;
}

}  // namespace camruler::server
