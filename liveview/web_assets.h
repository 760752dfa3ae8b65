#pragma once
/// The browser view's page (docs/live.md "Browser view"): the HTML, JavaScript and CSS of liveview/web/, compiled
/// into the library at build time (cmake/NanoteleopEmbedFiles.cmake), so `nanoteleop view` and `nanoteleop session`
/// serve it without the source tree. three.js is not among them: it is Debian's libjs-three, served from its
/// installed directory (ThreeJsDirectory()).

#include <cstddef>
#include <optional>
#include <string_view>

namespace nanoteleop::liveview {

/// One embedded file.
struct WebAsset {
  std::string_view path;          ///< URL path, "/index.html"
  std::string_view content_type;  ///< "text/html; charset=utf-8", from the extension
  std::string_view body;
};

/// The embedded file served at `path` ("/" is "/index.html"); nullopt for any other path.
std::optional<WebAsset> FindWebAsset(std::string_view path) noexcept;

/// The number of embedded files.
std::size_t NumWebAssets() noexcept;

/// The directory of three.min.js that the build found (Debian's /usr/share/javascript/three).
std::string_view ThreeJsDirectory() noexcept;

namespace internal {
/// What cmake/NanoteleopEmbedFiles.cmake generates.
struct EmbeddedFile {
  std::string_view path;
  std::string_view body;
};
extern const EmbeddedFile kEmbeddedFiles[];
extern const std::size_t kNumEmbeddedFiles;
}  // namespace internal

}  // namespace nanoteleop::liveview
