// The preset config files of deploy/configs/, compiled into the binaries so that `--preset NAME`
// works from any directory and inside a container. The table is generated at build time by
// cmake/embed_presets.cmake.
#pragma once

#include <span>
#include <string_view>

namespace longjump {

struct EmbeddedPreset {
  std::string_view name;  // file name without .textproto
  std::string_view text;  // the file's contents
};

std::span<const EmbeddedPreset> embedded_presets();

}  // namespace longjump
