#include "superz/base/progress_line.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <mutex>

namespace superz {
namespace {

ProgressOutput StderrOutput() {
  ProgressOutput out;
  out.file = stderr;
  out.terminal = ::isatty(STDERR_FILENO) == 1;
  winsize size{};
  if (out.terminal && ::ioctl(STDERR_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col >= 20)
    out.width = size.ws_col;
  return out;
}

std::mutex& OutputMutex() {
  static std::mutex mutex;
  return mutex;
}

ProgressOutput& Output() {
  static ProgressOutput output = StderrOutput();
  return output;
}

double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// "0.4 s", "12 s", "3 min 20 s".
std::string Duration(double s) {
  char text[32];
  if (s < 10)
    std::snprintf(text, sizeof text, "%.1f s", s);
  else if (s < 120)
    std::snprintf(text, sizeof text, "%.0f s", s);
  else
    std::snprintf(text, sizeof text, "%.0f min %02.0f s", std::floor(s / 60), std::fmod(s, 60));
  return text;
}

std::string Rate(double per_second, const std::string& unit) {
  char text[48];
  std::snprintf(text, sizeof text, per_second >= 100 ? "%.0f %s/s" : "%.3g %s/s", per_second,
                unit.c_str());
  return text;
}

}  // namespace

ProgressOutput CurrentProgressOutput() {
  std::lock_guard<std::mutex> lock(OutputMutex());
  return Output();
}

ProgressOutput SetProgressOutput(const ProgressOutput& output) {
  std::lock_guard<std::mutex> lock(OutputMutex());
  const ProgressOutput previous = Output();
  Output() = output;
  return previous;
}

ProgressLine::ProgressLine(std::string what, double total, std::string unit)
    : ProgressLine(std::move(what), total, std::move(unit), CurrentProgressOutput()) {}

ProgressLine::ProgressLine(std::string what, double total, std::string unit, ProgressOutput output,
                           Clock clock, double delay_s, double redraw_s)
    : what_(std::move(what)),
      unit_(std::move(unit)),
      total_(std::isfinite(total) && total > 0 ? total : 0),
      out_(output),
      clock_(clock ? std::move(clock) : Clock(SteadySeconds)),
      delay_s_(delay_s),
      redraw_s_(redraw_s) {
  start_ = clock_();
}

ProgressLine::~ProgressLine() { Finish(); }

double ProgressLine::seconds() const { return clock_() - start_; }

void ProgressLine::Update(double done, std::string_view detail) {
  if (finished_ || !out_.file) return;
  done_ = std::clamp(std::isfinite(done) ? done : 0.0, 0.0, total_);
  const double now = clock_(), elapsed = now - start_;
  if (elapsed < delay_s_) return;
  if (out_.terminal) {
    if (now - last_draw_ < redraw_s_) return;
    last_draw_ = now;
    Draw(done_, detail, false);
    return;
  }
  if (done_ >= total_) return;  // Finish says it, with the time
  const int tenth = total_ > 0 ? int(10 * done_ / total_) : 0;
  if (tenth == last_tenth_) return;
  last_tenth_ = tenth;
  Draw(done_, detail, false);
}

void ProgressLine::Finish() { End(total_, {}); }

void ProgressLine::Stop(std::string_view why) { End(done_, why); }

void ProgressLine::End(double done, std::string_view why) {
  if (finished_) return;
  finished_ = true;
  if (out_.file && shown_) Draw(done, why, true);
}

void ProgressLine::Draw(double done, std::string_view detail, bool final) {
  shown_ = true;
  const double elapsed = seconds();
  const double fraction = total_ > 0 ? done / total_ : 1.0;
  const double rate = elapsed > 0 ? done / elapsed : 0;
  std::string text = what_;
  char percent[16];
  std::snprintf(percent, sizeof percent, "%3.0f%%", 100 * fraction);
  if (out_.terminal) {
    constexpr int kBar = 20;
    const int filled = std::clamp(int(std::lround(kBar * fraction)), 0, kBar);
    text.resize(std::max<std::size_t>(text.size(), 10), ' ');
    text += " [" + std::string(std::size_t(filled), '#') +
            std::string(std::size_t(kBar - filled), '.') + "] " + percent;
  } else {
    text = "superz: " + text + " " + percent;
  }
  if (final && done < total_) {
    text += " stopped after " + Duration(elapsed);
    if (!detail.empty()) text += ": " + std::string(detail);
  } else if (final) {
    text += " in " + Duration(elapsed);
    if (rate > 0) text += ", " + Rate(rate, unit_);
  } else {
    if (rate > 0) text += "  " + Rate(rate, unit_);
    if (rate > 0 && done < total_) text += "  ETA " + Duration((total_ - done) / rate);
    if (!detail.empty()) text += "  " + std::string(detail);
  }
  if (out_.terminal) {
    // Kept within the line, so that a redraw never wraps onto a second one.
    if (int(text.size()) > out_.width - 1) text.resize(std::size_t(std::max(out_.width - 1, 0)));
    std::fprintf(out_.file, "\r\033[K%s%s", text.c_str(), final ? "\n" : "");
  } else {
    std::fprintf(out_.file, "%s\n", text.c_str());
  }
  std::fflush(out_.file);
}

}  // namespace superz
