#pragma once
// The viewer's script and style, embedded at build time from src/io/scene_html_*.js and
// src/io/scene_html.css (cmake/torrtSceneHtmlAssets.cmake generates their definitions).
#include <string_view>

namespace torrt::scene_html {

/// The page's JavaScript (all viewer scripts, in order).
std::string_view viewerScript();
/// The page's CSS.
std::string_view viewerStyle();

}  // namespace torrt::scene_html
