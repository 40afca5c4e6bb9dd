#include "superz/sim/god_object.h"

#include <algorithm>
#include <cmath>

namespace superz {
namespace {

constexpr double kTouch = 0.01;       // mm: a sphere this close to a surface is on it
constexpr int kMaxHits = 8;           // surface contacts followed in one step
constexpr long kMaxSubsteps = 4096;   // a teleport (seek, loop) is swept coarser, never hangs
constexpr double kSamePlane = 0.995;  // cos of the angle under which two planes are one
constexpr double kSameSurface = 0.7;  // cos 45°: the surface under the proxy continues a plane

}  // namespace

GodObject::GodObject(const ListContact& contact, const std::vector<ProxyMaterial>& materials,
                     double radius, double substep, PunctureHoles* holes)
    : contact_(contact),
      materials_(materials),
      radius_(std::max(0.0, radius)),
      substep_(substep > 0 ? substep : 0.5),
      blocking_(materials.size(), 1),
      holes_(holes),
      open_hole_(materials.size(), -1) {}

ListSurface GodObject::QueryLists(const Eigen::Vector3d& p, ProxyContact* out) const {
  ++out->queries;
  const ListSurface s = contact_.Nearest(p, radius_ + substep_, blocking_);
  out->work += s.work;
  return s;
}

ListSurface GodObject::Query(const Eigen::Vector3d& p, ProxyContact* out) {
  for (const Answer& a : answers_)
    if (a.valid && a.point == p) return a.surface;
  Answer& a = answers_[std::size_t(next_answer_)];
  next_answer_ ^= 1;
  a = {true, p, QueryLists(p, out)};
  return a.surface;
}

void GodObject::ForgetAnswers() {
  for (Answer& a : answers_) a.valid = false;
}

void GodObject::Reset(const Eigen::Vector3d& p_W) {
  proxy_ = p_W.allFinite() ? p_W : Eigen::Vector3d::Zero();
  clear_ = false;
  num_planes_ = 0;
  std::fill(blocking_.begin(), blocking_.end(), std::uint8_t(1));
  std::fill(open_hole_.begin(), open_hole_.end(), -1);
  ForgetAnswers();
  ProxyContact ignored;
  PushOut(&ignored);
}

void GodObject::PushOut(ProxyContact* out) {
  // A proxy that overlaps a material (a start in contact, or surfaces that moved) is put back on
  // the surface, along the normal; a few passes settle corners. A proxy that came through empty
  // space has nothing to query.
  if (clear_) return;
  for (int pass = 0; pass < 4; ++pass) {
    const ListSurface s = Query(proxy_, out);
    if (!s.found() || s.distance >= radius_ - kTouch) return;
    proxy_ += (radius_ - s.distance) * s.normal_W;
  }
}

Eigen::Vector3d GodObject::Constrain(const Eigen::Vector3d& goal) const {
  // Ruspini's projection onto the planes the goal lies behind: one plane, a line, or a corner.
  Eigen::Vector3d x = goal;
  for (int sweep = 0; sweep < 2; ++sweep)
    for (int i = 0; i < num_planes_; ++i) {
      const Plane& p = planes_[std::size_t(i)];
      const double behind = p.normal.dot(x - p.point);
      if (behind < 0) x -= behind * p.normal;
    }
  return x;
}

bool GodObject::Sweep(const Eigen::Vector3d& target, Plane* hit, ProxyContact* out) {
  const Eigen::Vector3d start = proxy_;
  const Eigen::Vector3d path = target - start;
  const double length = path.norm();
  if (!(length > 1e-12)) return false;
  if (!contact_.MayTouch(start, target, radius_ + substep_)) {
    proxy_ = target;
    clear_ = true;
    return false;
  }
  clear_ = false;
  const long n = std::clamp(long(std::ceil(length / substep_)), 1L, kMaxSubsteps);
  for (long k = 1; k <= n; ++k) {
    const Eigen::Vector3d y = start + path * (double(k) / double(n));
    const ListSurface s = Query(y, out);
    if (!s.found() || s.distance >= radius_ - kTouch) {
      proxy_ = y;
      continue;
    }
    // The first crossing: the sphere is put back on the surface there, along its normal.
    proxy_ = y + (radius_ - s.distance) * s.normal_W;
    hit->normal = s.normal_W;
    hit->point = proxy_;
    hit->material = s.material;
    return true;
  }
  return false;
}

void GodObject::RefreshPlanes(ProxyContact* out) {
  // A plane is the surface's tangent where the proxy met it; on a curved surface the proxy slides
  // off that tangent, so the plane of the surface under the proxy replaces it each step (the
  // local tangent plane of Salisbury and Tarr's implicit-surface proxy).
  if (num_planes_ == 0) return;
  const ListSurface s = Query(proxy_, out);
  if (!s.found() || s.distance > radius_ + substep_) return;
  int closest = -1;
  double best = kSameSurface;
  for (int i = 0; i < num_planes_; ++i) {
    const Plane& p = planes_[std::size_t(i)];
    if (p.material == s.material && p.normal.dot(s.normal_W) > best)
      best = p.normal.dot(s.normal_W), closest = i;
  }
  if (closest < 0) return;
  Plane& p = planes_[std::size_t(closest)];
  p.normal = s.normal_W;
  p.point = proxy_ + (radius_ - s.distance) * s.normal_W;
}

int GodObject::Deepest(const Eigen::Vector3d& x, const Eigen::Vector3d& goal, double* depth) const {
  int deepest = 0;
  *depth = -INFINITY;
  for (int i = 0; i < num_planes_; ++i) {
    const double d = planes_[std::size_t(i)].normal.dot(x - goal);
    if (d > *depth) *depth = d, deepest = i;
  }
  return deepest;
}

Eigen::Vector3d GodObject::Target(const Eigen::Vector3d& goal, const Eigen::Vector3d* previous,
                                  bool* sticking) const {
  *sticking = false;
  const Eigen::Vector3d free = Constrain(goal);
  if (!previous || num_planes_ == 0) return free;
  // Coulomb friction: the proxy stays where it was while the tangential pull k·|Δt| is within
  // μ·k·depth; beyond, it slips to the edge of the cone, behind the frictionless position.
  double depth;
  const Plane& contact = planes_[std::size_t(Deepest(free, goal, &depth))];
  const double mu = std::max(0.0, materials_[std::size_t(contact.material)].friction);
  const double penetration = std::max(0.0, depth);
  if (!(mu > 0 && penetration > 0)) return free;
  Eigen::Vector3d lag = *previous - free;
  lag -= lag.dot(contact.normal) * contact.normal;
  const double cone = mu * penetration;
  bool on_planes = true;
  for (int i = 0; i < num_planes_; ++i) {
    const Plane& p = planes_[std::size_t(i)];
    on_planes = on_planes && p.normal.dot(*previous - p.point) >= -kTouch;
  }
  if (on_planes && lag.norm() <= cone) {
    *sticking = true;
    return *previous;
  }
  return lag.norm() > 0 ? Eigen::Vector3d(free + lag * (cone / lag.norm())) : free;
}

void GodObject::SlideTowards(const Eigen::Vector3d& goal, const Eigen::Vector3d* previous,
                             ProxyContact* out) {
  for (int hits = 0; hits < kMaxHits; ++hits) {
    // The sweep goes only as far as friction lets the proxy go: beyond the cone's edge it would
    // check, sub-step by sub-step, a stretch of surface the proxy is then pulled back from.
    bool sticking;
    const Eigen::Vector3d target = Target(goal, previous, &sticking);
    if (sticking) {
      proxy_ = *previous;
      clear_ = false;
      out->sticking = true;
      return;
    }
    Plane plane;
    if (!Sweep(target, &plane, out)) return;
    const std::size_t m = std::size_t(plane.material);
    if (holes_ && !materials_[m].rigid && holes_->Covers(plane.material, proxy_)) {
      blocking_[m] = 0;  // through an open tunnel: no new puncture
      ForgetAnswers();
      continue;
    }
    // A plane like one already held replaces it (a curved surface under a sliding proxy); a new
    // one takes a free slot or the oldest's.
    int slot = -1;
    for (int i = 0; i < num_planes_; ++i)
      if (planes_[std::size_t(i)].normal.dot(plane.normal) > kSamePlane) slot = i;
    if (slot < 0) {
      if (num_planes_ == kMaxPlanes) {
        std::rotate(planes_.begin(), planes_.begin() + 1, planes_.end());
        slot = kMaxPlanes - 1;
      } else {
        slot = num_planes_++;
      }
    }
    planes_[std::size_t(slot)] = plane;
  }
}

ProxyContact GodObject::Update(const Eigen::Vector3d& goal) {
  ProxyContact out;
  if (!goal.allFinite()) return out;
  // A punctured material blocks again once the proxy has left it.
  for (std::size_t m = 0; m < blocking_.size(); ++m) {
    if (blocking_[m]) continue;
    blocking_[m] = 1;
    const ListSurface s = QueryLists(proxy_, &out);  // with m blocking, unlike the answers kept
    blocking_[m] = 0;
    if (!s.found() || s.material != int(m) || s.distance >= radius_ - kTouch) {
      blocking_[m] = 1;
      ForgetAnswers();
    }
    // The tunnel this proxy made runs on to where it is, and ends once it has left.
    if (holes_ && open_hole_[m] >= 0) holes_->Extend(open_hole_[m], proxy_);
    if (blocking_[m]) open_hole_[m] = -1;
  }
  PushOut(&out);
  RefreshPlanes(&out);

  // Planes stay only while the goal still presses on them.
  int kept = 0;
  for (int i = 0; i < num_planes_; ++i) {
    const Plane& p = planes_[std::size_t(i)];
    if (blocking_[std::size_t(p.material)] && p.normal.dot(goal - p.point) < 0)
      planes_[std::size_t(kept++)] = p;
  }
  num_planes_ = kept;

  // Only a proxy that was already on the surface may stick: one that arrives this step, from
  // however far in front, has nothing to stick to.
  const Eigen::Vector3d previous = proxy_;
  SlideTowards(goal, kept > 0 ? &previous : nullptr, &out);
  if (num_planes_ == 0) return out;
  // The plane pressed hardest at the frictionless position gives the contact's material, normal
  // and normal force.
  double depth;
  const Plane& contact = planes_[std::size_t(Deepest(Constrain(goal), goal, &depth))];
  const ProxyMaterial& material = materials_[std::size_t(contact.material)];
  out.in_contact = true;
  out.material = contact.material;
  out.normal_W = contact.normal;
  out.penetration = std::max(0.0, depth);
  out.planes = num_planes_;

  // Yield: a penetrable material gives way once the normal force passes its yield force.
  if (!material.rigid && material.stiffness * out.penetration > material.yield_force) {
    blocking_[std::size_t(contact.material)] = 0;
    ForgetAnswers();
    out.yielded_material = contact.material;
    if (holes_)
      open_hole_[std::size_t(contact.material)] = holes_->Open(contact.material, proxy_, radius_);
    int kept_planes = 0;
    for (int i = 0; i < num_planes_; ++i)
      if (planes_[std::size_t(i)].material != contact.material)
        planes_[std::size_t(kept_planes++)] = planes_[std::size_t(i)];
    num_planes_ = kept_planes;
    SlideTowards(goal, nullptr, &out);  // through the punctured material, frictionless
  }
  return out;
}

}  // namespace superz
