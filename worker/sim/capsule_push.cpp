#include "worker/sim/capsule_push.hpp"

#include <algorithm>
#include <cmath>

#include "worker/sim/dem/capsule_contact.hpp"

namespace longjump::sim {

CapsulePush push_sand(const dem::DemWorld& world, dem::Particles& p, const BodySandContact& law,
                      double max_disk_radius_m, const CapsuleMotion& m) {
  CapsulePush out;
  const double reach = m.radius_m + max_disk_radius_m;
  world.for_each_near(
      std::min(m.ax, m.bx) - reach, std::min(m.ay, m.by) - reach, std::max(m.ax, m.bx) + reach,
      std::max(m.ay, m.by) + reach, [&](std::uint32_t i) {
        const dem::CapsuleDiskContact c = dem::capsule_disk_contact(
            m.ax, m.ay, m.bx, m.by, m.radius_m, p.x[i], p.y[i], p.radius[i]);
        if (!c.touching) return;
        const double nx = c.normal_x, ny = c.normal_y;
        // The contact point on the capsule's surface, and both bodies' velocities there.
        const double px = c.point_x + nx * m.radius_m;
        const double py = c.point_y + ny * m.radius_m;
        const double body_vx = m.vx - m.omega * (py - m.com_y);
        const double body_vy = m.vy + m.omega * (px - m.com_x);
        const double disk_vx = p.vx[i] + p.omega[i] * p.radius[i] * ny;
        const double disk_vy = p.vy[i] - p.omega[i] * p.radius[i] * nx;
        const double rel_x = disk_vx - body_vx, rel_y = disk_vy - body_vy;
        const double approach = -(rel_x * nx + rel_y * ny);
        const double critical = 2.0 * std::sqrt(p.mass[i] * law.stiffness_N_per_m);
        const double f_n = std::max(
            0.0, law.stiffness_N_per_m * c.overlap_m + law.damping_ratio * critical * approach);
        const double tx = -ny, ty = nx;
        const double slip = rel_x * tx + rel_y * ty;
        const double f_t =
            -std::copysign(std::min(law.friction * f_n, critical * std::abs(slip)), slip);
        const double fx = f_n * nx + f_t * tx, fy = f_n * ny + f_t * ty;
        p.fx[i] += fx;
        p.fy[i] += fy;
        p.torque[i] -= p.radius[i] * f_t;
        out.fx_N -= fx;
        out.fy_N -= fy;
        out.torque_Nm -= (px - m.com_x) * fy - (py - m.com_y) * fx;
        out.min_contact_x_m = out.contacts == 0 ? px : std::min(out.min_contact_x_m, px);
        ++out.contacts;
      });
  return out;
}

}  // namespace longjump::sim
