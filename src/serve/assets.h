#pragma once
// The files of assets/serve/, compiled in by embed_assets.cmake so the page needs no install.
#include <span>
#include <string_view>

namespace warpreel::serve {

/// One file of the page: its name (no folder) and its bytes.
struct Asset {
  std::string_view name;
  std::string_view bytes;
};

/// Every file of assets/serve/, in name order.
std::span<const Asset> Assets();

}  // namespace warpreel::serve
