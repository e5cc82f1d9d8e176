#include "server/input_tally.h"

#include <fmt/format.h>

#include <charconv>
#include <sstream>

namespace canyon {

namespace {

struct Field {
  const char* name;
  TopicTally InputTally::*topic;
};
constexpr Field kTopics[] = {{"imu", &InputTally::imu},
                             {"epochs", &InputTally::epochs},
                             {"fixes", &InputTally::fixes},
                             {"odometry", &InputTally::odometry}};

bool readCount(std::istringstream& in, std::uint64_t& out) {
  std::string word;
  if (!(in >> word)) return false;
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), out);
  return ec == std::errc() && end == word.data() + word.size();
}

}  // namespace

std::string tallyBody(const InputTally& tally) {
  std::string out;
  for (const Field& f : kTopics) {
    const TopicTally& t = tally.*f.topic;
    out += fmt::format("{}{} {} {} {}", out.empty() ? "" : " ", f.name, t.rejected, t.lost, t.unjournaled);
  }
  return out;
}

OrRefusal<InputTally> tallyFromBody(const std::string& body) {
  std::istringstream in(body);
  InputTally tally;
  for (const Field& f : kTopics) {
    std::string name;
    TopicTally& t = tally.*f.topic;
    if (!(in >> name) || name != f.name || !readCount(in, t.rejected) || !readCount(in, t.lost) ||
        !readCount(in, t.unjournaled) || t.unjournaled > t.rejected)
      return Refusal{RefusalCode::InvalidValue,
                     fmt::format("counters '{}' are not '{}'", body, "imu R L U epochs R L U fixes R L U odometry R L U "
                                                                     "(counts, U <= R)")};
  }
  std::string extra;
  if (in >> extra) return Refusal{RefusalCode::InvalidValue, fmt::format("counters '{}': '{}' after the last", body, extra)};
  return tally;
}

}  // namespace canyon
