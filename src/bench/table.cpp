// The tables of `warpreel bench`: cells, aligned printing, CSV, and the scratch files sections use.
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include <fmt/format.h>

#include "bench/bench.h"

namespace warpreel::bench {

Cell Label(std::string text) {
  return {std::move(text), std::nullopt};
}

Cell Number(double value, const char* format) {
  return {fmt::format(fmt::runtime(format), value), value};
}

Cell None() {
  return {"—", std::nullopt};
}

namespace {

/// Columns a UTF-8 string takes in a terminal (every code point one column: no wide glyphs here).
std::size_t DisplayWidth(const std::string& s) {
  std::size_t n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80;
  return n;
}

std::string Pad(const std::string& s, std::size_t width, bool right) {
  std::string fill(width - std::min(width, DisplayWidth(s)), ' ');
  return right ? fill + s : s + fill;
}

}  // namespace

// CSV in long form (table, row, column, value), one line per cell: one file holds tables of
// different shapes. Numbers are written in full, labels as their text.
std::string Csv(const std::vector<Table>& tables) {
  auto quote = [](const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  std::string csv = "table,row,column,value\n";
  for (const Table& t : tables)
    for (std::size_t r = 0; r < t.rows.size(); ++r)
      for (std::size_t i = 0; i < t.rows[r].size() && i < t.columns.size(); ++i) {
        const Cell& cell = t.rows[r][i];
        if (!cell.value && cell.text == "—") continue;
        csv += fmt::format("{},{},{},{}\n", t.id, r + 1, quote(t.columns[i]),
                           cell.value ? fmt::format("{:.9g}", *cell.value) : quote(cell.text));
      }
  return csv;
}

void PrintTable(const Table& table) {
  std::vector<std::size_t> width(table.columns.size(), 0);
  for (std::size_t i = 0; i < table.columns.size(); ++i) width[i] = DisplayWidth(table.columns[i]);
  for (const auto& row : table.rows)
    for (std::size_t i = 0; i < row.size() && i < width.size(); ++i)
      width[i] = std::max(width[i], DisplayWidth(row[i].text));
  // A column is right-aligned when it holds numbers
  std::vector<bool> numeric(width.size(), false);
  for (const auto& row : table.rows)
    for (std::size_t i = 0; i < row.size() && i < width.size(); ++i)
      if (row[i].value) numeric[i] = true;
  std::string out = fmt::format("{}\n", table.title);
  auto line = [&](auto cell_text) {
    std::string s;
    for (std::size_t i = 0; i < width.size(); ++i)
      s += (i ? "  " : "") + Pad(cell_text(i), width[i], numeric[i]);
    while (!s.empty() && s.back() == ' ') s.pop_back();
    out += s + "\n";
  };
  line([&](std::size_t i) { return table.columns[i]; });
  std::size_t total = 0;
  for (std::size_t w : width) total += w;
  out += std::string(total + 2 * (width.size() - 1), '-') + "\n";
  for (const auto& row : table.rows)
    line([&](std::size_t i) { return i < row.size() ? row[i].text : std::string(); });
  for (const std::string& note : table.notes) out += note + "\n";
  fmt::print("{}\n", out);
  std::fflush(stdout);
}

ScratchDir::ScratchDir() {
  static int counter = 0;
  path = (std::filesystem::temp_directory_path() /
          fmt::format("warpreel-bench-{}-{}", ::getpid(), counter++))
             .string();
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  std::filesystem::remove_all(path, ec);
}

std::string ScratchDir::file(const std::string& name) const {
  return (std::filesystem::path(path) / name).string();
}

double FileBytes(const std::string& path) {
  std::error_code ec;
  auto n = std::filesystem::file_size(path, ec);
  return ec ? 0.0 : static_cast<double>(n);
}

}  // namespace warpreel::bench
