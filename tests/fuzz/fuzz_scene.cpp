// libFuzzer target: the scene loader on arbitrary bytes. A UserError (the message a user sees) is
// the expected answer to nonsense; any other exception, a crash, a leak or a hang is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz/check_scene.h"
#include "math/error.h"
#include "scene/load.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    warpreel::fuzz::CheckScene(warpreel::ParseScene(text, "fuzz.toml", "fuzz"));
  } catch (const warpreel::UserError&) {
  }
  return 0;
}
