#include "superz/devices/trajectory_player.h"

#include <cmath>

#include "superz/base/check.h"

namespace superz {
namespace {

const Trajectory& NonEmpty(const Trajectory& trajectory) {
  if (trajectory.empty()) throw InputError("trajectory player: the trajectory has no samples");
  return trajectory;
}

}  // namespace

ReplayMode ParseReplayMode(const std::string& name) {
  if (name == "kinematic") return ReplayMode::kKinematic;
  if (name == "dynamic") return ReplayMode::kDynamic;
  throw InputError("replay mode '" + name + "' is unknown; expected kinematic or dynamic");
}

std::string ToString(ReplayMode mode) {
  return mode == ReplayMode::kKinematic ? "kinematic" : "dynamic";
}

TrajectoryPlayer::TrajectoryPlayer(Trajectory trajectory, const PlayerOptions& options)
    : HapticDevice(options.device.preset.spec, SafetyLimits::FromPreset(options.device.preset)),
      trajectory_(std::move(trajectory)),
      mode_(options.mode),
      speed_(options.speed),
      loop_(options.loop),
      playhead_(NonEmpty(trajectory_).start_time()),
      target_(trajectory_.SampleAt(playhead_)),
      dynamics_(MakeDynamicsParams(options.device)) {
  dynamics_.Reset(target_.p_WD, target_.R_WD);
  Sense(&mutable_state());
}

double TrajectoryPlayer::Wrap(double t) const {
  const double t0 = trajectory_.start_time();
  const double d = trajectory_.duration();
  if (loop_ && d > 0) {
    double u = std::fmod(t - t0, d);
    if (u < 0) u += d;
    return t0 + u;
  }
  return std::min(std::max(t, t0), trajectory_.end_time());
}

bool TrajectoryPlayer::finished() const {
  if (loop_) return false;
  return speed_ >= 0 ? playhead_ >= trajectory_.end_time() : playhead_ <= trajectory_.start_time();
}

void TrajectoryPlayer::Seek(double t) {
  if (!std::isfinite(t)) return;
  playhead_ = Wrap(t);
  target_ = trajectory_.SampleAt(playhead_);
  dynamics_.Reset(target_.p_WD, target_.R_WD);
  Sense(&mutable_state());
  ResetVelocityWindow();
}

void TrajectoryPlayer::Sense(DeviceState* state) const {
  if (mode_ == ReplayMode::kKinematic) {
    state->p_WD = target_.p_WD;
    state->R_WD = target_.R_WD;
  } else {
    state->p_WD = dynamics_.sensed_position();
    state->R_WD = dynamics_.rotation();
  }
  state->buttons = target_.buttons;
}

void TrajectoryPlayer::DoOpen(DeviceState* state) { Sense(state); }

bool TrajectoryPlayer::DoStep(double T, const Eigen::Vector3d& f_W, const Eigen::Vector3d&,
                              DeviceState* state, DeviceCounters* counters) {
  const double advanced = playhead_ + speed_ * T;
  const double next = Wrap(advanced);
  const bool wrapped = next != advanced && loop_;
  const Eigen::Vector3d previous = target_.p_WD;
  playhead_ = next;
  target_ = trajectory_.SampleAt(playhead_);
  if (mode_ == ReplayMode::kDynamic) {
    // The hand moves as the trajectory does over this tick (no velocity across a loop's jump).
    const Eigen::Vector3d v =
        wrapped ? Eigen::Vector3d::Zero() : Eigen::Vector3d((target_.p_WD - previous) / T);
    if (!dynamics_.SetHandTarget(target_.p_WD, target_.R_WD, v, target_.buttons)) {
      ++counters->bad_targets;
    }
    dynamics_.Step(T, f_W, counters);
  }
  Sense(state);
  if (wrapped) RestartVelocityWindowAfterStep();
  return false;
}

}  // namespace superz
