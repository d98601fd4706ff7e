#pragma once
// A scene's titles, labels and captions with TeX math, typeset once before its first frame: the
// formulas by src/tex, the text between them measured in the text font, so every frame only
// places what is already laid out.
#include <map>
#include <memory>
#include <string>
#include <utility>

#include "render/drawlist.h"
#include "scene/scene.h"
#include "tex/typeset.h"

namespace warpreel {

/// How labels with dollars are drawn: typeset by TeX, or as their TeX source in the text font.
enum class MathMode { Tex, Plain };

class LabelBook {
 public:
  /// The label as typeset, or null for one drawn as it is written.
  std::shared_ptr<const TypesetLabel> find(const std::string& text, bool bold) const;
  /// Sets typeset on every Text of the list that has a label here: one place for every kind of
  /// text (titles, stage labels, chart captions), cheap for the many texts without a dollar.
  void attach(DrawList& list) const;
  bool empty() const { return labels_.empty(); }

 private:
  friend LabelBook TypesetLabels(const Scene&, MathMode, const tex::TypesetOptions&,
                                 tex::TypesetCounts*);
  std::map<std::pair<std::string, bool>, std::shared_ptr<const TypesetLabel>> labels_;
};

/// The book of the scene's texts with a dollar (none for MathMode::Plain). Throws UserError at the
/// label's file:line:col for math TeX rejects or a machine without TeX (see TypesetFormulas).
LabelBook TypesetLabels(const Scene& scene, MathMode mode, const tex::TypesetOptions& options = {},
                        tex::TypesetCounts* counts = nullptr);

}  // namespace warpreel
