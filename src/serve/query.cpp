#include "serve/query.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include <fmt/format.h>

#include "anim/timeline.h"
#include "math/error.h"
#include "math/names.h"
#include "scene/load.h"

namespace warpreel::serve {
namespace {

// A page needs a handful of overrides; hundreds would only be an attempt to slow the loader down
constexpr std::size_t kMaxSets = 64;
constexpr std::size_t kMaxSetLength = 512;

long WholeNumber(const QueryParams& params, std::string_view key, long lo, long hi) {
  auto it = params.find(std::string(key));
  const std::string& text = it->second;
  long value = 0;
  auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size())
    throw UserError(fmt::format("{}={}: expected a whole number", key, text));
  if (value < lo || value > hi)
    throw UserError(fmt::format("{}={}: must lie in [{}, {}]", key, text, lo, hi));
  return value;
}

std::string PercentDecoded(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '+') {
      out += ' ';
    } else if (s[i] != '%') {
      out += s[i];
    } else {
      int byte = 0;
      auto [end, error] =
          std::from_chars(s.data() + i + 1, s.data() + std::min(i + 3, s.size()), byte, 16);
      if (error != std::errc() || end != s.data() + i + 3)
        throw UserError(fmt::format("malformed escape in the query at \"{}\"", s.substr(i, 3)));
      out += static_cast<char>(byte);
      i += 2;
    }
  }
  return out;
}

}  // namespace

QueryParams ParseQueryString(std::string_view target) {
  QueryParams params;
  auto q = target.find('?');
  if (q == std::string_view::npos) return params;
  std::string_view query = target.substr(q + 1);
  query = query.substr(0, query.find('#'));
  while (!query.empty()) {
    std::string_view pair = query.substr(0, query.find('&'));
    query.remove_prefix(std::min(query.size(), pair.size() + 1));
    if (pair.empty()) continue;
    auto eq = pair.find('=');
    std::string key = PercentDecoded(pair.substr(0, eq));
    std::string value = eq == std::string_view::npos ? "" : PercentDecoded(pair.substr(eq + 1));
    params.emplace(std::move(key), std::move(value));
  }
  return params;
}

void RejectUnknownParams(const QueryParams& params, std::span<const std::string_view> allowed) {
  for (auto it = params.begin(); it != params.end(); it = params.upper_bound(it->first)) {
    const std::string& key = it->first;
    bool known = false;
    for (std::string_view a : allowed) known = known || key == a;
    if (!known) {
      std::string list;
      for (std::string_view a : allowed) list += fmt::format("{}{}", list.empty() ? "" : ", ", a);
      throw UserError(fmt::format("unknown query parameter \"{}\"{}; this request takes {}", key,
                                  DidYouMean(key, allowed), list.empty() ? "none" : list));
    }
    if (key != "set" && params.count(key) > 1)
      throw UserError(
          fmt::format("query parameter \"{}\" is given {} times", key, params.count(key)));
  }
}

ViewQuery ParseViewQuery(const QueryParams& params) {
  ViewQuery q;
  auto [first, last] = params.equal_range("set");
  for (auto it = first; it != last; ++it) {
    if (it->second.size() > kMaxSetLength)
      throw UserError(fmt::format("set={}...: longer than {} characters", it->second.substr(0, 40),
                                  kMaxSetLength));
    q.sets.push_back(it->second);
  }
  if (q.sets.size() > kMaxSets)
    throw UserError(
        fmt::format("{} set= overrides; at most {} per request", q.sets.size(), kMaxSets));
  // Upper bounds here only keep the numbers small; the scene decides the real range
  if (params.count("frame")) q.frame = static_cast<int>(WholeNumber(params, "frame", 0, 1'000'000));
  if (params.count("panel")) q.panel = static_cast<int>(WholeNumber(params, "panel", 1, 64)) - 1;
  if (params.count("stage")) q.stage = static_cast<int>(WholeNumber(params, "stage", 1, 4096)) - 1;
  if (params.count("frame") && q.stage)
    throw UserError("frame= and stage= exclude each other: a frame of the animation, or one stage");
  if (params.count("w")) q.width = static_cast<int>(WholeNumber(params, "w", 16, 3840));
  if (params.count("h")) q.height = static_cast<int>(WholeNumber(params, "h", 16, 2160));
  if (static_cast<long>(q.width) * q.height > kMaxPixels)
    throw UserError(fmt::format("w={}, h={}: more than {} pixels", q.width, q.height, kMaxPixels));
  return q;
}

Scene LoadViewScene(const std::string& scene_arg, const ViewQuery& q) {
  Scene scene = LoadScene(scene_arg, q.sets);
  if (scene.count > kMaxPoints)
    throw UserError(fmt::format(
        "{} points: the page draws at most {} per picture (warpreel render takes up to {})",
        scene.count, kMaxPoints, kMaxPointCount));
  int panels = static_cast<int>(scene.panels.size());
  if (q.panel >= panels)
    throw UserError(fmt::format("panel={}: the scene has panels 1 to {}", q.panel + 1, panels));
  int stages = static_cast<int>(scene.panels[q.panel].stages.size());
  if (q.stage && stages == 0)
    throw UserError(fmt::format("panel={}: a chart of estimates, with no stages", q.panel + 1));
  if (q.stage && *q.stage >= stages)
    throw UserError(fmt::format("stage={}: the panel has stages 1 to {}", *q.stage + 1, stages));
  int frames = FrameCount(SceneDuration(scene), kFps);
  if (q.frame >= frames)
    throw UserError(
        fmt::format("frame={}: the scene has frames 0 to {} at {} fps", q.frame, frames - 1, kFps));
  return scene;
}

std::string ShellQuote(std::string_view arg) {
  bool safe = !arg.empty();
  for (char c : arg)
    safe = safe && (std::isalnum(static_cast<unsigned char>(c)) ||
                    std::string_view("_-./=:,+@%").find(c) != std::string_view::npos);
  if (safe) return std::string(arg);
  std::string quoted = "'";
  for (char c : arg) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

}  // namespace warpreel::serve
