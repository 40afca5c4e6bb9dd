#include "superz/devices/trajectory.h"

#include <algorithm>
#include <cmath>

#include "superz/base/check.h"

namespace superz {

Eigen::Quaterniond SlerpShortArc(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b,
                                 double u) {
  double d = a.dot(b);
  Eigen::Vector4d bc = b.coeffs();
  if (d < 0) {  // q and −q are the same rotation: go the short way
    d = -d;
    bc = -bc;
  }
  double wa, wb;
  if (d > 1 - 1e-12) {
    wa = 1 - u;  // nearly parallel: linear is exact to rounding
    wb = u;
  } else {
    const double theta = std::acos(std::min(1.0, d));
    const double s = std::sin(theta);
    wa = std::sin((1 - u) * theta) / s;
    wb = std::sin(u * theta) / s;
  }
  Eigen::Quaterniond q;
  q.coeffs() = wa * a.coeffs() + wb * bc;
  q.normalize();
  return q;
}

void Trajectory::AddSample(const TrajectorySample& s, bool with_buttons, bool with_force) {
  t.push_back(s.t);
  p_WD.push_back(s.p_WD);
  R_WD.push_back(s.R_WD);
  if (with_buttons) buttons.push_back(s.buttons);
  if (with_force) f_W.push_back(s.f_W);
}

TrajectorySample Trajectory::StoredSample(std::size_t i) const {
  TrajectorySample s;
  s.t = t[i];
  s.p_WD = p_WD[i];
  s.R_WD = R_WD[i];
  if (has_buttons()) s.buttons = buttons[i];
  if (has_force()) s.f_W = f_W[i];
  return s;
}

TrajectorySample Trajectory::SampleAt(double time) const {
  SUPERZ_DCHECK(!t.empty(), "SampleAt on an empty trajectory");
  if (!(time > t.front())) return StoredSample(0);  // also NaN
  if (time >= t.back()) return StoredSample(t.size() - 1);
  // i: last sample with t[i] <= time < t[i + 1].
  const std::size_t i = std::size_t(std::upper_bound(t.begin(), t.end(), time) - t.begin()) - 1;
  if (time == t[i]) return StoredSample(i);
  const double u = (time - t[i]) / (t[i + 1] - t[i]);
  TrajectorySample s;
  s.t = time;
  s.p_WD = p_WD[i] + u * (p_WD[i + 1] - p_WD[i]);
  s.R_WD = SlerpShortArc(R_WD[i], R_WD[i + 1], u);
  if (has_buttons()) s.buttons = buttons[i];
  if (has_force()) s.f_W = f_W[i] + u * (f_W[i + 1] - f_W[i]);
  return s;
}

}  // namespace superz
