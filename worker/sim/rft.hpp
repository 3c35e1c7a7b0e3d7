// Resistive force theory (sand.mode RFT, docs/model.md "The resistive-force pit"): the sand as a
// local force law on the body's surface instead of a bed of disks. It is the fast, approximate
// option for exploring; the DEM pit stays the default and the reference.
//
// Each capsule's outline is cut into elements about kElementLength_m long, each a small plate as
// wide as its segment. An element below the undisturbed surface (y < 0) whose outward normal
// leads its motion into the sand feels, per unit area,
//
//   static:  zeta |z| (alpha_x, alpha_z)(beta, gamma)   (Li, Zhang & Goldman 2013, Science 339,
//            1408: the generic coefficients of its supplementary materials, scaled by one
//            factor zeta for a given sand);
//   inertial: C rho (v . n)^2 against its normal, the granular inertial drag that dominates at
//            landing speeds (Katsuragi & Durian 2007, Nature Physics 3, 420; added to RFT as in
//            Agarwal et al. 2021, Science Advances 7, eabe0631),
//
// where z is its depth, beta the plate's angle from the horizontal, gamma the angle of its
// velocity below the horizontal, v its velocity and n its outward normal. The static stress is
// rate-independent; below regularisation_speed_mps it is scaled down with the speed, as
// regularised Coulomb friction is, so that a body at rest is held and does not chatter.
//
// Coulomb friction along a face: the static stress's part along the face, opposing the face's
// slip, is raised to at least surface_friction times its part against the face (regularised by
// the slip's speed as above). Li et al.'s fit gives a horizontal plate sliding horizontally only
// 0.36 times its bearing along it (alpha_x / alpha_z at beta = gamma = 0), the friction of their
// plates; a body's surface on sand has its own (sand.body_friction, the DEM's capsule contacts'
// too). It acts on the static stress alone, the depth term that is frictional in origin (as the
// k z term of Katsuragi & Durian's law): the inertial pressure is the momentum given to the sand
// the face sets moving with it, which does not slip along the face.
//
// What it leaves out (by construction of RFT): the surface's memory (a heel's trough, the heap
// ahead of a ploughing segment: every element meets level, undisturbed sand), elasticity (no
// rebound), and the width of a footing (the stress is local).
//
// Must never: allocate, do I/O, or throw (it runs for every capsule at every body step).
#pragma once

#include "worker/sim/dem/capsule_contact.hpp"

namespace longjump::sim::rft {

/// The generic coefficients of Li, Zhang & Goldman (2013), normalised so that a horizontal plate
/// pushed straight down has alpha_z = 1 (their sum of the A and B terms).
struct GenericCoefficients {
  double A00 = 0.206, A10 = 0.169, B11 = 0.212, B01 = 0.358, Bm11 = 0.055;
  double C11 = -0.124, C01 = 0.253, Cm11 = 0.007, D10 = 0.088;
};

/// The stress coefficients, in units of zeta: alpha_x opposes the velocity's horizontal part
/// (positive: a drag), alpha_z acts upward. beta in [-pi/2, pi/2] counterclockwise from the
/// direction of horizontal motion; gamma in [-pi/2, pi/2], positive moving down. Given as
/// cosines and sines, so that the force loop needs no trigonometry.
struct Alpha {
  double x = 0, z = 0;
};
Alpha generic_alpha(double cos_beta, double sin_beta, double cos_gamma, double sin_gamma);

/// The law of one config (sand.rft_*, whose defaults and sources are in
/// worker/sand_model_config.cpp's rft_law).
struct Law {
  double scale_N_per_m3 = 0;  // zeta
  double dynamic_coefficient = 0;
  double bulk_density_kg_m3 = 0;
  double regularisation_speed_mps = 0;
  // The Coulomb friction of the body's surface on sand (sand.body_friction, the DEM's too): the
  // stress along a face is at least this times the stress against it, opposing its slip.
  double surface_friction = 0;
};

/// Elements per outline: sides and caps are cut into pieces no longer than this.
inline constexpr double kElementLength_m = 0.01;

/// What the sand does to one capsule at one instant.
struct CapsuleReaction {
  double fx_N = 0, fy_N = 0, torque_Nm = 0;  // about (com_x, com_y)
  bool in_sand = false;                      // some of it lies below the surface
  double min_x_in_sand_m = 0;                // its smallest x below the surface (if in_sand)
  double deepest_m = 0;                      // its lowest point's depth (if in_sand)
};

/// The sand's force and torque on a capsule `width_m` across, from its shape and rigid motion.
/// Its reaction_scale and footprint_width_m (the DEM slab's) are not used.
CapsuleReaction capsule_reaction(const Law& law, const dem::KinematicCapsule& capsule,
                                 double width_m);

/// The smallest x of the part of the capsule below y = 0, and its depth; false if none is.
bool lowest_reach(const dem::KinematicCapsule& capsule, double& min_x_m, double& deepest_m);

}  // namespace longjump::sim::rft
