#include "core/formation.h"

#include <cmath>

namespace swarm::core {

Mat3 WindToNed(double chi_rad, double gamma_rad) {
  const double cc = std::cos(chi_rad), sc = std::sin(chi_rad);
  const double cg = std::cos(gamma_rad), sg = std::sin(gamma_rad);
  Mat3 r;
  // Eq. (2)
  r << cg * cc, -sc, sg * cc,
       cg * sc, cc, sg * sc,
       -sg, 0.0, cg;
  return r;
}

FrameKinematics Frame(FrameType type, const LeaderState& s) {
  FrameKinematics f;
  const double chi = s.chi_rad, chid = s.chi_dot_radps, chidd = s.chi_ddot_radps2;
  const double gam = s.gamma_rad, gamd = s.gamma_dot_radps, gamdd = s.gamma_ddot_radps2;
  switch (type) {
    case FrameType::kCourse: {
      const double c = std::cos(chi), sn = std::sin(chi);
      f.r << c, -sn, 0.0, sn, c, 0.0, 0.0, 0.0, 1.0;  // Eq. (16)
      f.omega_radps = Vec3(0.0, 0.0, chid);           // Eq. (22), third case
      f.omega_dot_radps2 = Vec3(0.0, 0.0, chidd);
      break;
    }
    case FrameType::kWind: {
      f.r = WindToNed(chi, gam);
      const double cg = std::cos(gam), sg = std::sin(gam);
      f.omega_radps = Vec3(-chid * sg, gamd, chid * cg);  // Eq. (22), second case
      f.omega_dot_radps2 =
          Vec3(-chidd * sg - chid * gamd * cg, gamdd, chidd * cg - chid * gamd * sg);
      break;
    }
    case FrameType::kBody: {
      // Eq. (17) with psi = chi, theta = gamma, phi = roll. The body rates
      // (what a gyro reads, Eq. 22 first case) follow from the Euler rates:
      // p = phi' - psi' s_theta, q = theta' c_phi + psi' c_theta s_phi,
      // r = -theta' s_phi + psi' c_theta c_phi.
      const double ps = chi, th = gam, ph = s.roll_rad;
      const double psd = chid, thd = gamd, phd = s.roll_dot_radps;
      const double psdd = chidd, thdd = gamdd, phdd = s.roll_ddot_radps2;
      const double cps = std::cos(ps), sps = std::sin(ps);
      const double cth = std::cos(th), sth = std::sin(th);
      const double cph = std::cos(ph), sph = std::sin(ph);
      f.r << cps * cth, cps * sth * sph - sps * cph, cps * sth * cph + sps * sph,
             sps * cth, sps * sth * sph + cps * cph, sps * sth * cph - cps * sph,
             -sth, cth * sph, cth * cph;
      f.omega_radps = Vec3(phd - psd * sth, thd * cph + psd * cth * sph,
                           -thd * sph + psd * cth * cph);
      f.omega_dot_radps2 = Vec3(
          phdd - psdd * sth - psd * thd * cth,
          thdd * cph - thd * phd * sph + psdd * cth * sph - psd * thd * sth * sph +
              psd * cth * phd * cph,
          -thdd * sph - thd * phd * cph + psdd * cth * cph - psd * thd * sth * cph -
              psd * cth * phd * sph);
      break;
    }
  }
  return f;
}

void Clearance::Evaluate(double t_s, Vec3* p, Vec3* p_dot, Vec3* p_ddot) const {
  for (int i = 0; i < 3; ++i) {
    const SignalValue v = axis[i].Evaluate(t_s);
    (*p)[i] = v.f;
    (*p_dot)[i] = v.f_dot;
    (*p_ddot)[i] = v.f_ddot;
  }
}

Desired DesiredState(const PointKinematics& leader, const FrameKinematics& frame,
                     const Clearance& clearance, double t_s) {
  Vec3 pr, pr_dot, pr_ddot;
  clearance.Evaluate(t_s, &pr, &pr_dot, &pr_ddot);
  const Vec3& w = frame.omega_radps;
  const Vec3& wd = frame.omega_dot_radps2;
  Desired d;
  d.p_m = leader.p_m + frame.r * pr;                                   // Eqs. (14), (15)
  d.v_mps = leader.v_mps + frame.r * (pr_dot + w.cross(pr));           // Eqs. (18), (20)
  d.a_mps2 = leader.a_mps2 + frame.r * (pr_ddot + 2.0 * w.cross(pr_dot) + wd.cross(pr) +
                                        w.cross(w.cross(pr)));         // Eqs. (19), (21)
  return d;
}

}  // namespace swarm::core
