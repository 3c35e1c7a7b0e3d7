#include "master/report/animation.hpp"

#include <sodium.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>

#include "master/report/run_record.hpp"

namespace longjump::report {
namespace {

std::string base64(const std::vector<unsigned char>& bytes) {
  std::string text(sodium_base64_ENCODED_LEN(bytes.size(), sodium_base64_VARIANT_ORIGINAL), '\0');
  sodium_bin2base64(text.data(), text.size(), bytes.data(), bytes.size(),
                    sodium_base64_VARIANT_ORIGINAL);
  text.pop_back();  // the terminating NUL
  return text;
}

void put_int16(std::vector<unsigned char>& out, double value) {
  const auto v = static_cast<std::int16_t>(std::clamp(std::lround(value), -32768L, 32767L));
  const auto u = static_cast<std::uint16_t>(v);
  out.push_back(static_cast<unsigned char>(u & 0xff));
  out.push_back(static_cast<unsigned char>(u >> 8));
}

void put_byte(std::vector<unsigned char>& out, double value) {
  out.push_back(static_cast<unsigned char>(std::clamp(std::lround(value), 0L, 255L)));
}

std::string pack(const SandFrame& f, double x0_m, double speed_scale_mps) {
  std::vector<unsigned char> bytes;
  bytes.reserve(6 * f.x_m.size());
  for (std::size_t i = 0; i < f.x_m.size(); ++i) {
    put_int16(bytes, (f.x_m[i] - x0_m) * 1000.0);
    put_int16(bytes, f.y_m[i] * 1000.0);
    put_byte(bytes, f.radius_m[i] * 10000.0);
    put_byte(bytes, f.speed_mps[i] / speed_scale_mps * 255.0);
  }
  return base64(bytes);
}

std::size_t nearest_row(const std::vector<double>& times, double t) {
  const auto it = std::lower_bound(times.begin(), times.end(), t);
  if (it == times.end()) return times.size() - 1;
  const auto k = static_cast<std::size_t>(it - times.begin());
  return k > 0 && t - times[k - 1] < *it - t ? k - 1 : k;
}

}  // namespace

std::string animation_json(const RunConfig& config, const SolutionFiles& s,
                           const AnimationOptions& o) {
  nlohmann::ordered_json j;
  std::vector<std::vector<double>> columns;  // x, y, angle per segment
  j["segments"] = nlohmann::ordered_json::array();
  for (const auto& seg : config.body().segments()) {
    j["segments"].push_back({{"name", seg.name()},
                             {"back", -seg.com_from_proximal_m()},
                             {"front", seg.length_m() - seg.com_from_proximal_m()},
                             {"radius", seg.capsule_radius_m()}});
    for (const char* c : {"_x", "_y", "_angle"}) {
      try {
        columns.push_back(s.motion.column(seg.name() + c));
      } catch (const std::runtime_error& e) {
        throw ReportError(std::string("motion.sto: ") + e.what());
      }
    }
  }
  const std::vector<double> time = s.motion.column("time");
  if (time.empty()) throw ReportError("motion.sto has no rows");

  // The sand frames kept, and the origin of their packed x.
  std::vector<std::size_t> kept;
  const std::size_t step = s.frames.size() <= o.max_sand_frames
                               ? 1
                               : (s.frames.size() + o.max_sand_frames - 1) / o.max_sand_frames;
  for (std::size_t f = 0; f < s.frames.size(); f += step) kept.push_back(f);
  if (!s.frames.empty() && kept.back() != s.frames.size() - 1) kept.push_back(s.frames.size() - 1);
  double x0 = 0;
  bool any = false;
  for (const auto* list : {&s.frames, &s.marks}) {
    for (const auto& f : *list) {
      for (const double x : f.x_m) {
        x0 = any ? std::min(x0, x) : x;
        any = true;
      }
    }
  }
  x0 = std::floor(x0);
  j["speedScale"] = o.speed_scale_mps;
  j["x0"] = x0;
  j["mark"] = s.touched_down ? s.landing_mark_x_m : 0.0;
  j["touched"] = s.touched_down;

  const auto body_at = [&](double t) {
    const std::size_t r = nearest_row(time, t);
    std::vector<double> body;
    for (const auto& c : columns) body.push_back(std::round(c[r] * 1e4) / 1e4);
    return body;
  };
  j["frames"] = nlohmann::ordered_json::array();
  j["sand"] = nlohmann::ordered_json::array();
  // Without sand frames (sand.mode RFT or NONE: no disks) the body alone, from the lead before
  // its first contact to the end.
  const double first_t = !kept.empty()    ? s.frames[kept.front()].t_s
                         : s.touched_down ? s.first_contact_time_s
                                          : time.back();
  const double last_t = kept.empty() ? time.back() : first_t;
  for (double t = std::max(0.0, first_t - o.lead_s); t < last_t - 1e-9; t += o.lead_interval_s) {
    j["frames"].push_back(
        {{"t", std::round(t * 1e4) / 1e4}, {"sand", kept.empty() ? -1 : 0}, {"body", body_at(t)}});
  }
  if (kept.empty())
    j["frames"].push_back({{"t", time.back()}, {"sand", -1}, {"body", body_at(time.back())}});
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const SandFrame& f = s.frames[kept[k]];
    j["sand"].push_back(pack(f, x0, o.speed_scale_mps));
    j["frames"].push_back({{"t", f.t_s}, {"sand", k}, {"body", body_at(f.t_s)}});
  }
  j["marks"] = nlohmann::ordered_json::array();
  for (const auto& m : s.marks)
    j["marks"].push_back({{"t", m.t_s}, {"data", pack(m, x0, o.speed_scale_mps)}});

  // Names and numbers only, but a segment's name is the config's: keep <, > and & out of the
  // <script> element whatever it is.
  std::string text = j.dump();
  std::string safe;
  for (const char c : text) {
    if (c == '<')
      safe += "\\u003c";
    else if (c == '>')
      safe += "\\u003e";
    else if (c == '&')
      safe += "\\u0026";
    else
      safe += c;
  }
  return safe;
}

SandFrame decode_sand(const std::string& text, double x0_m, double speed_scale_mps) {
  std::vector<unsigned char> bytes(text.size());
  std::size_t length = 0;
  if (sodium_base642bin(bytes.data(), bytes.size(), text.data(), text.size(), nullptr, &length,
                        nullptr, sodium_base64_VARIANT_ORIGINAL) != 0 ||
      length % 6 != 0)
    throw ReportError("not a packed sand frame");
  SandFrame f;
  const auto int16 = [&](std::size_t at) {
    return static_cast<double>(static_cast<std::int16_t>(bytes[at] | (bytes[at + 1] << 8)));
  };
  for (std::size_t at = 0; at < length; at += 6) {
    f.x_m.push_back(x0_m + int16(at) / 1000.0);
    f.y_m.push_back(int16(at + 2) / 1000.0);
    f.radius_m.push_back(bytes[at + 4] / 10000.0);
    f.speed_mps.push_back(bytes[at + 5] / 255.0 * speed_scale_mps);
  }
  return f;
}

}  // namespace longjump::report
