// The data of a solution's landing animation, as the report's JavaScript plays it on a <canvas>:
// the body's capsules and the sand's disks coloured by speed (the paper's Fig. 3).
//
// Size (README "The report"): every sand frame simulate wrote (one each
// simulation.sand_frame_interval_s, 20 ms) up to `max_sand_frames`, beyond which they are thinned
// evenly (the last kept); every disk of a frame, packed in 6 bytes (x and y in whole millimetres
// as 16-bit integers from an origin, the radius in tenths of a millimetre and the speed in 255ths
// of `speed_scale_mps` as bytes), base64-encoded: about 8 characters a disk, 1.3 MB for a landing
// of 66 frames of 2400 disks. Before the first sand frame, body-only frames every 20 ms over
// `lead_s` show the approach, over the sand of the first frame. Without sand frames (sand.mode RFT
// or NONE) the body alone, every 20 ms from `lead_s` before its first contact to the end.
//
// Pure: traces in, JSON text out.
#pragma once

#include <string>
#include <vector>

#include "common/config.hpp"
#include "common/storage_reader.hpp"
#include "master/report/solution_files.hpp"

namespace longjump::report {

struct AnimationOptions {
  std::size_t max_sand_frames = 100;
  double speed_scale_mps = 3.0;  // as landing.svg's panels: this fast or faster is the last colour
  double lead_s = 0.3;
  double lead_interval_s = 0.02;
};

/// {"segments": [{"name", "back", "front", "radius"}] (m, along the axis from the centre of
/// mass), "speedScale", "x0" (m), "mark" (m, J1), "frames": [{"t", "sand" (index into "sand"),
/// "body": [x, y, angle_deg per segment]}], "sand": [base64], "marks": [{"t", "data"}]}.
/// Safe to put inside <script>: no '<', '>' or '&'.
std::string animation_json(const RunConfig& config, const SolutionFiles& solution,
                           const AnimationOptions& options = {});

/// Decodes one base64 sand record back (for tests): x, y, radius, speed per disk.
SandFrame decode_sand(const std::string& base64, double x0_m, double speed_scale_mps);

}  // namespace longjump::report
