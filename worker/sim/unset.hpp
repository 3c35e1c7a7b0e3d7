// A model number with no default of its own. The config owns every default of the model
// (common/config.cpp fills them, docs/model.md gives their sources) and build_sand_model copies
// them into the simulation's structs; a test or benchmark that builds a struct by hand sets each
// number it uses. A struct field left unset is NaN, which every validation refuses by name, so a
// forgotten field is an error and never a second, silent default.
#pragma once

#include <limits>

namespace longjump::sim {

inline constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();

}  // namespace longjump::sim
