// libFuzzer target: the --set parser. A fixed valid scene (stages, keyframes, a view, highlights)
// takes up to four KEY=VALUE overrides cut from the input at NUL bytes; a UserError is the
// expected answer, anything else a bug.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz/check_scene.h"
#include "math/error.h"
#include "scene/load.h"

namespace {

constexpr const char* kScene = R"(title = "fuzz"
[points]
pattern = "jittered"
count = 64
seed = 3

[view]
scale = 1.2

[[stage]]
warp = "square"
hold = 0.5

[[stage]]
warp = "ggx_ndf"
transition = 1
hold = 1
alpha_x = { keys = [[0, 0.5], [1.5, 0.05]], ease = "cubic" }

[[stage]]
warp = "triangle_fold"
p = [0, 0]
q = [1, 0]
r = [0, 1]

[highlight]
ids = [1, 2, 3]
)";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> sets(1);
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] != 0)
      sets.back() += static_cast<char>(data[i]);
    else if (sets.size() < 4)
      sets.emplace_back();
  }
  try {
    warpreel::fuzz::CheckScene(warpreel::ParseScene(kScene, "scene.toml", "scene", sets));
  } catch (const warpreel::UserError&) {
  }
  return 0;
}
