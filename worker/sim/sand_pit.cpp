#include "worker/sim/sand_pit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace longjump::sim {
namespace {

// Appends global column k of the floating window's pit (block column k mod columns, tile
// floor(k / columns)), settled as in the block, in block order.
void append_column(const SandModel& m, long k, dem::Particles& p) {
  const dem::Particles& block = m.block.particles;
  const auto columns = static_cast<long>(m.columns);
  const long b = ((k % columns) + columns) % columns;
  const double offset_m =
      m.pit_start_m + static_cast<double>((k - b) / columns) * m.block_length_m();
  for (std::size_t i = 0; i < block.size(); ++i) {
    if (static_cast<long>(m.column_of[i]) == b)
      p.add(offset_m + block.x[i], block.y[i], block.radius[i], block.mass[i]);
  }
}

// FULL: the block tiled over the pit. FLOATING: the window's columns from the rear, so that its
// front column is the last `front_count` particles.
dem::Particles initial_particles(const SandModel& m, long first_column, std::size_t& front_count) {
  const dem::Particles& block = m.block.particles;
  dem::Particles p;
  if (m.mode == SandMode::kFull) {
    const auto tiles = static_cast<long>(std::llround(m.pit_length_m / m.block_length_m()));
    for (long t = 0; t < tiles; ++t) {
      for (std::size_t i = 0; i < block.size(); ++i) {
        p.add(m.pit_start_m + static_cast<double>(t) * m.block_length_m() + block.x[i], block.y[i],
              block.radius[i], block.mass[i]);
      }
    }
    return p;
  }
  const auto columns = static_cast<long>(m.columns);
  for (long k = first_column; k < first_column + columns; ++k) {
    const std::size_t before = p.size();
    append_column(m, k, p);
    front_count = p.size() - before;
  }
  return p;
}

// The window's rear column for a rear at `rear_x_m`, never in front of the pit's start: behind it
// is the runway, where no sand may be laid (a body coming down there is short of the pit).
long rear_column_for(const SandModel& m, double rear_x_m) {
  return std::max(0L, static_cast<long>(std::floor((rear_x_m - m.pit_start_m) / m.column_width_m)));
}

}  // namespace

SandPit::SandPit(const SandModel& model, double rear_x_m)
    : model_(model),
      first_column_(rear_column_for(model, rear_x_m)),
      world_(model.contact, model.gravity_mps2, {},
             initial_particles(model, first_column_, front_count_)) {
  if (model_.mode == SandMode::kFloating) world_.set_frozen(front_members(), true);
  set_walls();
  world_.set_capsule_law(model_.body.law);  // the body's segments, set by the landing each step
  // A mark is made in the sand, not on a grain in flight: a disk counts up to one largest radius
  // above the level the bed was cut to (y = 0), where a grain thrown onto the surface lies.
  world_.set_mark_height(model_.bed_spec.max_radius_m);
}

std::vector<std::uint32_t> SandPit::front_members() const {
  const std::size_t n = world_.particles().size();
  std::vector<std::uint32_t> ids(front_count_);
  for (std::size_t k = 0; k < front_count_; ++k)
    ids[k] = static_cast<std::uint32_t>(n - front_count_ + k);
  return ids;
}

double SandPit::rear_x_m() const {
  if (model_.mode == SandMode::kFull) return model_.pit_start_m;
  return model_.pit_start_m + static_cast<double>(first_column_) * model_.column_width_m;
}

double SandPit::front_x_m() const {
  if (model_.mode == SandMode::kFull) return model_.pit_start_m + model_.pit_length_m;
  return rear_x_m() + model_.block_length_m();
}

void SandPit::set_walls() {
  const double floor_y = -model_.depth_m();
  if (model_.mode == SandMode::kFull) {
    world_.set_walls({{0, floor_y, 0, 1},
                      {model_.pit_start_m, 0, 1, 0},
                      {model_.pit_start_m + model_.pit_length_m, 0, -1, 0}});
    return;
  }
  // Beyond each end of the window a rigid surface at y = 0 (an apron) stands for the pit's sand
  // there and carries whatever is thrown or pushed out; a wall up to the surface closes the
  // window's end below it. A wall to any height would throw splashed sand back in. The front
  // wall is just beyond the frozen front column, which holds the window's ragged face. The rear
  // wall touches the rearmost disk that could reach the rear apron, rather than cutting the
  // column boundary: a disk inside a wall or an apron when it moves would be fired out.
  const dem::Particles& p = world_.particles();
  double rear = std::numeric_limits<double>::infinity(), front = -rear;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (world_.frozen(i)) {
      front = std::max(front, p.x[i] + p.radius[i]);
    } else if (p.y[i] < p.radius[i]) {
      rear = std::min(rear, p.x[i] - p.radius[i]);
    }
  }
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // Along the tangent t = (-normal_y, normal_x): the rear wall runs up (+y), the front wall down
  // (-y), both aprons towards -x. The end walls own the corners at the surface.
  world_.set_walls({{0, floor_y, 0, 1},
                    {rear, 0, 1, 0, -kInf, 0, false, true},
                    {rear, 0, 0, 1, 0, kInf, false, false},
                    {front, 0, -1, 0, 0, kInf, true, false},
                    {front, 0, 0, 1, -kInf, 0, false, false}});
}

std::optional<double> SandPit::lay_rear_x(const SandModel& model,
                                          std::span<const dem::KinematicCapsule> body) {
  double low_y = std::numeric_limits<double>::infinity(), low_x = 0;
  double body_rear = std::numeric_limits<double>::infinity();
  for (const dem::KinematicCapsule& c : body) {
    body_rear = std::min({body_rear, c.ax - c.radius_m, c.bx - c.radius_m});
    for (const auto& [x, y] : {std::pair{c.ax, c.ay}, std::pair{c.bx, c.by}}) {
      const double bottom = y - c.radius_m;
      if (x > model.pit_start_m - model.coupling_margin_m && bottom < low_y) {
        low_y = bottom;
        low_x = x;
      }
    }
  }
  if (!(low_y < model.coupling_margin_m)) return std::nullopt;
  return std::min(low_x - 0.25 * model.block_length_m(), body_rear - model.window_rear_margin_m);
}

bool SandPit::touches_the_runway(const SandModel& model,
                                 std::span<const dem::KinematicCapsule> body, bool laid) {
  for (const dem::KinematicCapsule& c : body) {
    for (const auto& [x, y] : {std::pair{c.ax, c.ay}, std::pair{c.bx, c.by}}) {
      if (y - c.radius_m < 0 && (!laid || x < model.pit_start_m)) return true;
    }
  }
  return false;
}

std::size_t SandPit::follow(std::span<const dem::KinematicCapsule> body, double t_s) {
  double front = -std::numeric_limits<double>::infinity();
  double rear = std::numeric_limits<double>::infinity();
  for (const dem::KinematicCapsule& c : body) {
    front = std::max({front, c.ax + c.radius_m, c.bx + c.radius_m});
    rear = std::min({rear, c.ax - c.radius_m, c.bx - c.radius_m});
  }
  return follow(front, rear, t_s);
}

std::size_t SandPit::follow(double body_front_x_m, double body_rear_x_m, double t_s) {
  if (model_.mode != SandMode::kFloating) return 0;
  std::size_t moved = 0;
  const auto columns = static_cast<long>(model_.columns);
  while (front_x_m() < body_front_x_m + model_.window_lead_m &&
         rear_x_m() + model_.column_width_m <= body_rear_x_m - model_.window_rear_margin_m) {
    // The sand behind the rear column's front edge leaves, recorded first: the imprint the body
    // left there. It is whatever lies there now, not the column's own disks, some of which the
    // landing threw or pushed on: those stay in the window, with the body.
    const double cut_x = rear_x_m() + model_.column_width_m;
    SandSnapshot mark;
    mark.t_s = t_s;
    std::vector<std::uint32_t> behind;
    const dem::Particles& p = world_.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!(p.x[i] < cut_x)) continue;
      behind.push_back(static_cast<std::uint32_t>(i));
      mark.x.push_back(p.x[i]);
      mark.y.push_back(p.y[i]);
      mark.radius.push_back(p.radius[i]);
      mark.vx.push_back(p.vx[i]);
      mark.vy.push_back(p.vy[i]);
    }
    marks_.push_back(std::move(mark));
    // The frozen front column thaws, in its settled place; the next column, settled in the place
    // the pit's sand would be, enters beyond it as the new frozen front.
    world_.set_frozen(front_members(), false);
    world_.remove(behind);
    dem::Particles column;
    append_column(model_, first_column_ + columns, column);
    world_.append(column);
    front_count_ = column.size();
    world_.set_frozen(front_members(), true);
    ++first_column_;
    set_walls();
    ++moved;
    ++moved_;
  }
  return moved;
}

std::string SandPit::escaped() const {
  const dem::Particles& p = world_.particles();
  const double e = model_.escape_distance_m;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!(p.x[i] > rear_x_m() - e && p.x[i] < front_x_m() + e && p.y[i] > -model_.depth_m() - e &&
          p.y[i] < e)) {
      return "a sand disk escaped the pit to (" + std::to_string(p.x[i]) + ", " +
             std::to_string(p.y[i]) + ") m, beyond sand.escape_distance_m = " + std::to_string(e) +
             " m";
    }
  }
  return {};
}

std::string SandPit::behind_window(std::span<const dem::KinematicCapsule> body) const {
  if (model_.mode != SandMode::kFloating) return {};
  const double rear = rear_x_m();
  for (const dem::KinematicCapsule& c : body) {
    for (const auto& [x, y] : {std::pair{c.ax, c.ay}, std::pair{c.bx, c.by}}) {
      // Behind the pit's start is the runway: a part there is short of the pit (the landing's
      // check), not behind the window.
      const double back = x - c.radius_m;
      if (back < rear && back >= model_.pit_start_m && y - c.radius_m < 0) {
        return "a body segment reached (" + std::to_string(back) + ", " +
               std::to_string(y - c.radius_m) + ") m, behind the floating window's rear at " +
               std::to_string(rear) + " m, where its sand has been taken away (more " +
               "sand.window_rear_margin_m keeps sand there)";
      }
    }
  }
  return {};
}

SandSnapshot SandPit::snapshot(double t_s) const {
  SandSnapshot s;
  s.t_s = t_s;
  const dem::Particles& p = world_.particles();
  s.x = p.x;
  s.y = p.y;
  s.radius = p.radius;
  s.vx = p.vx;
  s.vy = p.vy;
  return s;
}

}  // namespace longjump::sim
