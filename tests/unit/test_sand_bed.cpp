// The settled bed: packing fraction and determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/config.hpp"
#include "tests/support/lab_bed.hpp"
#include "worker/model_config.hpp"
#include "worker/sim/dem/dem_world.hpp"
#include "worker/sim/dem/settled_bed.hpp"
#include "worker/sim/sand_model.hpp"
#include "worker/sim/sand_pit.hpp"

namespace longjump::sim::dem {
namespace {

BedSpec small_bed() {
  BedSpec spec = testing::lab_bed_spec(0.3, 0.15);
  spec.contact.rolling_friction = 0.2;
  return spec;
}

TEST(SandBed, SettlesToARandomDensePacking) {
  const BedSpec spec = small_bed();
  const SettledBed bed = settle_bed(spec);
  ASSERT_TRUE(bed.settled) << "after " << bed.settle_time_s << " s";
  std::printf("packing test: %zu disks settled in %.3f s simulated\n", bed.particles.size(),
              bed.settle_time_s);
  // Away from the walls and the cut surface by two diameters.
  const double margin = 4 * spec.max_radius_m;
  const double phi = packing_fraction(bed.particles, margin, spec.length_m - margin,
                                      -spec.depth_m + margin, -margin);
  EXPECT_GE(phi, 0.80);
  EXPECT_LE(phi, 0.85);
  for (std::size_t i = 0; i < bed.particles.size(); ++i) {
    // Level with the surface, but for the top layer's elastic rebound once the weight above it
    // is cut away.
    EXPECT_LE(bed.particles.y[i] + bed.particles.radius[i], 0.05 * spec.max_radius_m);
    EXPECT_GE(bed.particles.y[i] - bed.particles.radius[i], -spec.depth_m - 1e-3);
  }
}

TEST(SandBed, IsBitIdenticalForTheSameSpecAndDiffersWithTheSeed) {
  BedSpec spec = small_bed();
  spec.length_m = 0.12;
  spec.depth_m = 0.08;
  const SettledBed a = settle_bed(spec), b = settle_bed(spec);
  EXPECT_EQ(a.particles.x, b.particles.x);
  EXPECT_EQ(a.particles.y, b.particles.y);
  spec.seed = 2;
  EXPECT_NE(settle_bed(spec).particles.x, a.particles.x);
}

// Fastest disk after `steps` steps of a world built from the block with the bed's own law: a
// settled block is at rest in it.
double fastest_after(const BedSpec& spec, const SettledBed& bed, int steps) {
  const std::vector<Wall> box = {{0, -spec.depth_m, 0, 1}, {0, 0, 1, 0}, {spec.length_m, 0, -1, 0}};
  DemWorld world(spec.contact, spec.gravity_mps2, box, bed.particles);
  const double dt = bed_time_step_s(spec);
  for (int k = 0; k < steps; ++k) world.step(dt);
  double fastest = 0;
  const Particles& p = world.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    fastest = std::max(fastest, std::hypot(p.vx[i], p.vy[i]));
  return fastest;
}

// A world made from the block starts each latching contact on its loading branch: the block
// is poured and relaxed with that spring, so it rests there as the elastic bed does. (Relaxed
// with the latch it kept the overlaps of its softer pour as plastic ones, and a world made from it
// pushed them apart at its first step: 0.16 m/s here, the whole landing bed thrown up.)
TEST(SandBed, ABedWithTheLatchingSpringRestsInAWorldMadeFromIt) {
  BedSpec spec = small_bed();
  spec.length_m = 0.2;
  spec.depth_m = 0.1;
  const SettledBed elastic = settle_bed(spec);
  spec.contact.unloading_stiffness_ratio = 6.25;
  const SettledBed latched = settle_bed(spec);
  ASSERT_TRUE(latched.settled);
  const double elastic_speed = fastest_after(spec, elastic, 2000);
  const double latched_speed = fastest_after(spec, latched, 2000);
  std::printf("fastest disk after 2000 steps: %.2e m/s (elastic block), %.2e m/s (latched)\n",
              elastic_speed, latched_speed);
  EXPECT_LT(latched_speed, spec.settle_speed_mps);
}

// The config's field: 1 is the elastic spring; a ratio under 1 (unloading softer than loading,
// which would make energy), or none, is refused naming the field; the step resolves the
// unloading branch, so 1.6e5 N/m latched 6.25 times steps as the elastic 1e6 N/m does.
TEST(SandBed, TheLatchingRatioIsCheckedAndSetsTheStep) {
  RunConfig c = make_effective(load_preset("paper-case1"));
  c.mutable_sand()->set_normal_stiffness_n_per_m(1e6);
  c.mutable_sand()->set_unloading_stiffness_ratio(1.0);
  const double elastic_dt = build_sand_model(c, false).dt_s;
  EXPECT_EQ(build_sand_model(c, false).contact.unloading_stiffness_ratio, 1.0);
  c.mutable_sand()->set_normal_stiffness_n_per_m(1e6 / 6.25);
  c.mutable_sand()->set_unloading_stiffness_ratio(6.25);
  const SandModel latched = build_sand_model(c, false);
  EXPECT_EQ(latched.contact.unloading_stiffness_ratio, 6.25);
  EXPECT_NEAR(latched.dt_s, elastic_dt, 1e-12 * elastic_dt);
  // Left out of a config that was not made effective: the field is named, not taken as 0.
  c.mutable_sand()->clear_unloading_stiffness_ratio();
  try {
    build_sand_model(c, false);
    FAIL() << "a config without the ratio was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sand.unloading_stiffness_ratio"), std::string::npos)
        << e.what();
  }
  c.mutable_sand()->set_unloading_stiffness_ratio(0.5);
  try {
    build_sand_model(c, false);
    FAIL() << "a ratio of 0.5 was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sand.unloading_stiffness_ratio"), std::string::npos)
        << e.what();
  }
}

// A bed needs more than four disk radii each way; the field that is too small is the one named.
// The simulation's structs hold no model defaults of their own (worker/sim/unset.hpp: the
// config owns them): a number left unset is refused by name, not run as a second default.
TEST(SandBed, ANumberLeftUnsetIsRefusedByName) {
  const auto error_of = [](const auto& run) -> std::string {
    try {
      run();
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  };
  BedSpec spec = small_bed();
  spec.pour_friction = BedSpec{}.pour_friction;
  EXPECT_NE(error_of([&] { settle_bed(spec); }).find("sand.pour_friction = nan"),
            std::string::npos);
  spec = small_bed();
  spec.contact.k_t_over_k_n = ContactParams{}.k_t_over_k_n;
  EXPECT_NE(error_of([&] { settle_bed(spec); }).find("sand.tangential_stiffness_ratio = nan"),
            std::string::npos);
  spec = small_bed();
  spec.particle_density_kg_m3 = BedSpec{}.particle_density_kg_m3;
  EXPECT_NE(error_of([&] { settle_bed(spec); }).find("sand.particle_density_kg_m3 = nan"),
            std::string::npos);
  // A capsule with no law, and a law left unset.
  const ContactParams contact = small_bed().contact;
  Particles one;
  one.add(0, 0.01, 0.005, 0.001);
  DemWorld world(contact, 9.81, {}, one);
  const KinematicCapsule capsule{};
  EXPECT_NE(error_of([&] {
              world.set_capsules({&capsule, 1});
            }).find("set_capsule_law"),
            std::string::npos);
  CapsuleContactLaw law{1e6, 0.5, 0.6};
  law.friction = CapsuleContactLaw{}.friction;
  EXPECT_NE(error_of([&] { world.set_capsule_law(law); }).find("sand.body_friction = nan"),
            std::string::npos);
  EXPECT_EQ(error_of([&] { world.set_capsule_law({1e6, 0.5, 0.6}); }), "");
  EXPECT_EQ(error_of([&] { world.set_capsules({&capsule, 1}); }), "");
}

TEST(SandBed, ABedTooSmallForItsDisksNamesTheFieldThatIsTooSmall) {
  const RunConfig base = make_effective(load_preset("paper-case1"));
  const auto error_of = [](const RunConfig& c) -> std::string {
    try {
      build_sand_model(c, false);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  RunConfig shallow = base;
  shallow.mutable_sand()->set_pit_depth_m(0.04);  // 4 x 12 mm is 0.048
  const std::string depth = error_of(shallow);
  EXPECT_NE(depth.find("sand.pit_depth_m = 0.04"), std::string::npos) << depth;
  RunConfig short_window = base;
  short_window.mutable_sand()->set_window_length_m(0.04);
  short_window.mutable_sand()->set_window_lead_m(0.01);  // each less than the window, as required
  short_window.mutable_sand()->set_window_rear_margin_m(0.01);
  const std::string length = error_of(short_window);
  EXPECT_NE(length.find("sand.window_length_m = 0.04"), std::string::npos) << length;
  EXPECT_EQ(error_of(base), "");
}

// What a worker's settling refuses, the master's check (build_sand_model without settling, as
// validate_problem calls it) refuses too, naming the field: before, `settle_speed_mps: 0` passed
// the master and every worker answered UNAVAILABLE, leaving the run waiting for good. And what one
// evaluation or settling can cost is bounded, whatever the config.
TEST(SandBed, TheMastersCheckRefusesWhatTheWorkersSettlingWouldAndBoundsTheWork) {
  const RunConfig base = make_effective(load_preset("paper-case1"));
  const auto error_of = [&](void (*change)(RunConfig&)) -> std::string {
    RunConfig c = base;
    change(c);
    try {
      build_sand_model(c, false);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  struct Bad {
    void (*change)(RunConfig&);
    const char* needle;
  };
  const Bad bad[] = {
      {[](RunConfig& c) { c.mutable_sand()->set_settle_speed_mps(0); },
       "sand.settle_speed_mps = 0"},
      {[](RunConfig& c) { c.mutable_sand()->set_pour_friction(-1); }, "sand.pour_friction = -1"},
      {[](RunConfig& c) { c.mutable_sand()->set_settle_time_limit_s(100); },
       "sand.settle_time_limit_s = 100"},
      {[](RunConfig& c) { c.mutable_sand()->set_steps_per_contact(5000); },
       "sand.steps_per_contact = 5000"},
      // 3.4e7 disks, a few GB a worker.
      {[](RunConfig& c) {
         c.mutable_sand()->set_min_radius_m(1e-4);
         c.mutable_sand()->set_max_radius_m(1.5e-4);
       },
       "sand.min_radius_m = 1e-04 is not allowed (allowed: radii that leave at most 1e6 disks"},
      {[](RunConfig& c) {
         c.mutable_sand()->set_mode(v1::FULL);
         c.mutable_sand()->set_pit_length_m(9e5);
       },
       "sand.pit_length_m = 9e+05"},
      // A sand step of femtoseconds: 1e9 of them a body step.
      {[](RunConfig& c) { c.mutable_sand()->set_normal_stiffness_n_per_m(1e20); },
       "sand.settle_time_limit_s = 4 is not allowed (allowed: at most 1e8 steps of the bed's "},
      {[](RunConfig& c) {
         c.mutable_sand()->set_normal_stiffness_n_per_m(1e20);
         c.mutable_sand()->set_settle_time_limit_s(0);  // no settling: the landing's bound
       },
       "sand.normal_stiffness_N_per_m = 1e+20"},
  };
  for (const Bad& b : bad) {
    const std::string error = error_of(b.change);
    EXPECT_NE(error.find(b.needle), std::string::npos) << b.needle << ": " << error;
    EXPECT_NE(error.find("is not allowed (allowed: "), std::string::npos) << error;
  }
  EXPECT_EQ(error_of([](RunConfig&) {}), "");
  // The full pit of the paper's length is well inside the bound.
  EXPECT_EQ(error_of([](RunConfig& c) { c.mutable_sand()->set_mode(v1::FULL); }), "");
}

// sand.mode RFT builds no bed (nothing to settle) and takes the resistive-force law from the
// config; each of its fields is checked in every mode, naming the field and the value.
TEST(SandBed, TheResistiveForcePitHasNoBedAndItsLawIsChecked) {
  RunConfig c = make_effective(load_preset("paper-case1"));
  // Left unset by make_effective: the hash of a config from before the fields is unchanged.
  EXPECT_FALSE(c.sand().has_rft_scale_n_per_m3());
  EXPECT_FALSE(c.sand().has_rft_dynamic_coefficient());
  EXPECT_FALSE(c.sand().has_rft_bulk_density_kg_m3());
  EXPECT_FALSE(c.sand().has_rft_regularisation_speed_mps());
  EXPECT_EQ(build_sand_model(c, false).rft.scale_N_per_m3, 4.67e5);  // the default
  c.mutable_sand()->set_mode(v1::RFT);
  c.mutable_sand()->set_rft_scale_n_per_m3(3e5);
  const SandModel rft = build_sand_model(c);  // settles nothing: no disks
  EXPECT_EQ(rft.mode, SandMode::kRft);
  EXPECT_TRUE(rft.block.particles.x.empty());
  EXPECT_EQ(rft.rft.scale_N_per_m3, 3e5);
  EXPECT_EQ(rft.pit_start_m, c.sand().pit_start_m());
  // Coulomb friction along a face: the body's surface on sand, one coefficient for both pits.
  EXPECT_EQ(rft.rft.surface_friction, c.sand().body_friction());
  struct Bad {
    const char* field;
    void (*set)(v1::SandConfig&);
    const char* value;
  };
  const Bad bad[] = {
      {"sand.rft_scale_N_per_m3", [](v1::SandConfig& s) { s.set_rft_scale_n_per_m3(-1); }, "-1"},
      {"sand.rft_dynamic_coefficient",
       [](v1::SandConfig& s) { s.set_rft_dynamic_coefficient(-0.5); }, "-0.5"},
      {"sand.rft_bulk_density_kg_m3", [](v1::SandConfig& s) { s.set_rft_bulk_density_kg_m3(0); },
       "0"},
      {"sand.rft_regularisation_speed_mps",
       [](v1::SandConfig& s) { s.set_rft_regularisation_speed_mps(0); }, "0"},
  };
  for (const v1::SandMode mode : {v1::RFT, v1::FLOATING}) {
    for (const Bad& b : bad) {
      RunConfig wrong = c;
      wrong.mutable_sand()->set_mode(mode);
      b.set(*wrong.mutable_sand());
      try {
        build_sand_model(wrong, false);
        ADD_FAILURE() << b.field << " = " << b.value << " was accepted";
      } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find(std::string(b.field) + " = " + b.value),
                  std::string::npos)
            << e.what();
      }
    }
  }
  EXPECT_EQ(parse_sand_mode("rft"), v1::RFT);
}

// Touching the ground outside the landing area nearer the board than the nearest break is a
// failure (World Athletics TR 30.1). A body part touches the runway when its surface does: a heel
// capsule (radius 3 cm) whose axis end is 1 cm above the board behind the pit's start has touched
// it, one 4 cm above has not; before the sand is laid, anywhere. (Until 2026-12-25 the landing
// judged the axis, so the first heel was not short.)
TEST(SandPit, ABodyTouchesTheRunwayWhereItsSurfaceComesBelowTheBoard) {
  const SandModel m = build_sand_model(make_effective(load_preset("paper-case1")), false);
  const auto heel = [&](double x_m, double axis_y_m) {
    return KinematicCapsule{x_m - 0.1, axis_y_m + 0.05, x_m, axis_y_m, 0.03, x_m, axis_y_m};
  };
  const double behind = m.pit_start_m - 0.2, over = m.pit_start_m + 0.5;
  const KinematicCapsule grazing = heel(behind, 0.01), clear = heel(behind, 0.04);
  EXPECT_TRUE(SandPit::touches_the_runway(m, {&grazing, 1}, true));
  EXPECT_FALSE(SandPit::touches_the_runway(m, {&clear, 1}, true));
  const KinematicCapsule in_the_pit = heel(over, -0.05);
  EXPECT_FALSE(SandPit::touches_the_runway(m, {&in_the_pit, 1}, true));
  EXPECT_TRUE(SandPit::touches_the_runway(m, {&in_the_pit, 1}, false));
}

}  // namespace
}  // namespace longjump::sim::dem
