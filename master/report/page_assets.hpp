// The report page's style sheet and script, kept apart from the code that writes the page.
//
// The script: clicking a selected point of the front (or a solution's button) shows that
// solution's section and hides the others; each section's animation decodes its data (see
// animation.hpp) when first shown and draws its frames on the <canvas>, played at half speed
// (a 20 ms frame every 40 ms) or scrubbed with the slider. After drawing a frame it sets the
// canvas's data-frame and data-disks-drawn attributes, which the tests read from the DOM.
#pragma once

#include <string_view>

namespace longjump::report {

std::string_view report_css();
/// Valid as XML character data inside //<![CDATA[ ... //]]> (no "]]>").
std::string_view report_script();

}  // namespace longjump::report
