#include "superz/base/warnings.h"

#include <cstdio>
#include <map>
#include <memory>
#include <mutex>

namespace superz {
namespace {

void DefaultSink(std::string_view, std::string_view message) {
  std::fprintf(stderr, "superz: warning: %.*s\n", int(message.size()), message.data());
}

struct Channel {
  std::mutex mutex;
  std::shared_ptr<const WarningSink> sink = std::make_shared<const WarningSink>(DefaultSink);
  std::map<std::string, std::size_t, std::less<>> index;  // key → position in counts
  std::vector<WarningCount> counts;                       // in order of first report
};

Channel& TheChannel() {
  static Channel* channel = new Channel;  // never destroyed: reports may come from static dtors
  return *channel;
}

}  // namespace

bool Warn(std::string_view key, std::string_view message) {
  Channel& c = TheChannel();
  std::shared_ptr<const WarningSink> sink;
  {
    std::lock_guard<std::mutex> lock(c.mutex);
    const auto it = c.index.find(key);
    if (it != c.index.end()) {
      ++c.counts[it->second].count;
      return false;
    }
    c.index.emplace(std::string(key), c.counts.size());
    c.counts.push_back({std::string(key), std::string(message), 1});
    sink = c.sink;
  }
  (*sink)(key, message);
  return true;
}

WarningSink SetWarningSink(WarningSink sink) {
  Channel& c = TheChannel();
  auto next =
      std::make_shared<const WarningSink>(sink ? std::move(sink) : WarningSink(DefaultSink));
  std::lock_guard<std::mutex> lock(c.mutex);
  WarningSink previous = *c.sink;
  c.sink = std::move(next);
  return previous;
}

std::vector<WarningCount> WarningCounts() {
  Channel& c = TheChannel();
  std::lock_guard<std::mutex> lock(c.mutex);
  return c.counts;
}

long WarningCountOf(std::string_view key) {
  Channel& c = TheChannel();
  std::lock_guard<std::mutex> lock(c.mutex);
  const auto it = c.index.find(key);
  return it == c.index.end() ? 0 : c.counts[it->second].count;
}

void ResetWarnings() {
  Channel& c = TheChannel();
  std::lock_guard<std::mutex> lock(c.mutex);
  c.index.clear();
  c.counts.clear();
}

}  // namespace superz
