#pragma once
// Typesetting a scene's formulas: those not in the cache are set by one latex run and one
// dvisvgm run for all of them (a page each), in a sandbox, and their outlines kept in the cache.
#include <string>
#include <vector>

#include "tex/cache.h"
#include "tex/path.h"
#include "tex/sandbox.h"

namespace warpreel::tex {

/// A formula (the TeX between a label's dollars) and where its label is written, for errors.
struct FormulaSource {
  std::string tex;
  std::string where;  ///< "file:line:col"
};

/// The longest formula accepted: beyond it a label is a document, not a formula.
inline constexpr std::size_t kMaxFormulaBytes = 4096;

/// The packages TeX and dvisvgm come from, named in the error of a machine without them.
inline constexpr const char* kTexPackages = "texlive-latex-base dvisvgm";

struct TypesetOptions {
  std::string cache_folder = DefaultCacheFolder();
  Limits limits;
};

/// What a call did, for the tests and the bench: formulas set by TeX, found in the cache, and
/// the TeX runs started (latex and dvisvgm, the version queries included).
struct TypesetCounts {
  int typeset = 0, cached = 0, processes = 0;
};

/// The formulas' outlines, in order. Each distinct formula is set at most once. Throws
/// UserError as "<where>: in label: <TeX's message> ..." for a formula TeX rejects, for one over
/// kMaxFormulaBytes, or naming kTexPackages when latex or dvisvgm is missing and a formula is
/// not in the cache.
std::vector<Formula> TypesetFormulas(const std::vector<FormulaSource>& formulas,
                                     const TypesetOptions& options = {},
                                     TypesetCounts* counts = nullptr);

}  // namespace warpreel::tex
