#include "liveview/web_assets.h"

namespace nanoteleop::liveview {
namespace {

std::string_view ContentTypeOf(std::string_view path) noexcept {
  const auto ends_with = [&](std::string_view suffix) { return path.ends_with(suffix); };
  if (ends_with(".html")) return "text/html; charset=utf-8";
  if (ends_with(".js")) return "text/javascript; charset=utf-8";
  if (ends_with(".css")) return "text/css; charset=utf-8";
  return "application/octet-stream";
}

}  // namespace

std::optional<WebAsset> FindWebAsset(std::string_view path) noexcept {
  if (path == "/") path = "/index.html";
  for (std::size_t i = 0; i < internal::kNumEmbeddedFiles; ++i) {
    const internal::EmbeddedFile& file = internal::kEmbeddedFiles[i];
    if (file.path == path) return WebAsset{file.path, ContentTypeOf(file.path), file.body};
  }
  return std::nullopt;
}

std::size_t NumWebAssets() noexcept { return internal::kNumEmbeddedFiles; }

std::string_view ThreeJsDirectory() noexcept { return NANOTELEOP_THREE_JS_DIR; }

}  // namespace nanoteleop::liveview
