// The report page (README "The report"): one self-contained HTML file, also well-formed XML
// (every element closed, the script in CDATA), with inline SVG charts, the inlined landing
// sequences, and a script that makes the front clickable and plays the animations.
//
// Sections: the run's facts; the front (for three objectives its three pairwise projections)
// with hypervolume and archive size against generation; then one section per selected solution
// with its landing, animation, lower-limb activations and axial joint forces. A light report
// (written during a run) has no solution sections.
//
// Pure: everything it shows is passed in.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "master/report/run_record.hpp"
#include "master/report/selection.hpp"
#include "master/report/solution_files.hpp"

namespace longjump::report {

struct SolutionReport {
  Selection selection;
  ArchiveRow row;                      // its archive.csv row
  std::optional<SolutionFiles> files;  // absent when it could not be re-simulated
  std::string animation_json;          // animation.hpp's, empty without files
  std::string outcome;                 // what re-simulating it gave, said in its section
  bool reproduced = false;             // the re-simulated objectives equal the archive's
};

struct PageInput {
  const RunRecord* run = nullptr;
  std::vector<SolutionReport> solutions;
  bool light = false;  // written during the run: no solutions were re-simulated
};

/// "J1 distance (m)" for distance_m, and so on; a benchmark column as it is.
std::string objective_label(const std::string& column);

/// The muscles of the config that cross a leg joint (the hip and every joint below it), in the
/// config's order; every muscle if the body has no joint named "hip".
std::vector<std::string> lower_limb_muscles(const RunConfig& config);

std::string report_html(const PageInput& input);

/// The words a full report's page begins with after `generation` of `generations` (what
/// holds_full_report looks for).
std::string full_report_caption(std::size_t generation, std::size_t generations);

}  // namespace longjump::report
