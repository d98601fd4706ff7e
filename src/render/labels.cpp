#include "render/labels.h"

#include <cairo.h>
#include <fmt/format.h>

#include <cstring>
#include <memory>
#include <vector>

#include "math/error.h"
#include "render/raster_text.h"
#include "render/svg_xml.h"
#include "tex/split.h"

namespace warpreel {
namespace {

struct SceneText {
  std::string text;
  bool bold;
  std::string where;
};

/// Every text of the scene a frame may show, as the composer draws it (titles bold).
std::vector<SceneText> SceneTexts(const Scene& scene) {
  std::vector<SceneText> texts;
  const auto where = [&](const std::string& w) { return w.empty() ? scene.source : w; };
  texts.push_back({scene.title, true, where(scene.title_where)});
  for (const Panel& panel : scene.panels) {
    texts.push_back({panel.title, true, where(panel.title_where)});
    for (const Stage& stage : panel.stages)
      texts.push_back({stage.label, false, where(stage.label_where)});
    if (panel.chart) texts.push_back({panel.chart->label, false, where(panel.chart->label_where)});
  }
  std::erase_if(texts, [](const SceneText& t) { return !tex::HasMathSyntax(t.text); });
  return texts;
}

}  // namespace

std::shared_ptr<const TypesetLabel> LabelBook::find(const std::string& text, bool bold) const {
  const auto it = labels_.find({text, bold});
  return it == labels_.end() ? nullptr : it->second;
}

void LabelBook::attach(DrawList& list) const {
  if (labels_.empty()) return;
  for (DrawItem& item : list.items)
    if (Text* text = std::get_if<Text>(&item);
        text && !text->typeset && std::memchr(text->utf8.data(), '$', text->utf8.size()))
      text->typeset = find(text->utf8, text->bold);
}

LabelBook TypesetLabels(const Scene& scene, MathMode mode, const tex::TypesetOptions& options,
                        tex::TypesetCounts* counts) {
  LabelBook book;
  if (mode == MathMode::Plain) return book;
  const std::vector<SceneText> texts = SceneTexts(scene);
  // Split every label first, so all the scene's formulas go to TeX together
  std::vector<std::vector<tex::Segment>> segments;
  std::vector<tex::FormulaSource> formulas;
  for (const SceneText& t : texts) {
    try {
      segments.push_back(tex::SplitMath(t.text));
    } catch (const UserError& e) {
      throw UserError(fmt::format("{}: in label: {}", t.where, e.what()));
    }
    for (const tex::Segment& s : segments.back())
      if (s.math) formulas.push_back({s.text, t.where});
  }
  std::vector<tex::Formula> set = tex::TypesetFormulas(formulas, options, counts);
  std::size_t next = 0;
  // The text runs measured as the raster draws them; large, since unhinted advances scale
  using SurfacePtr = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
  using ContextPtr = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;
  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1), cairo_surface_destroy);
  ContextPtr context(cairo_create(surface.get()), cairo_destroy);
  cairo_t* cr = context.get();
  TextPainter painter;
  constexpr double kSize = 256;
  for (std::size_t i = 0; i < texts.size(); ++i) {
    auto label = std::make_shared<TypesetLabel>();
    for (const tex::Segment& s : segments[i])
      if (s.math) label->formulas.push_back(std::move(set[next++]));
    std::size_t formula = 0;
    for (const tex::Segment& s : segments[i]) {
      TypesetLabel::Run run;
      run.x = label->advance;
      if (s.math) {
        run.formula = &label->formulas[formula++];
        label->advance += kMathScale * run.formula->advance;
      } else {
        run.utf8 = ValidUtf8(s.text);
        label->advance += painter.advance(cr, run.utf8, kSize, texts[i].bold) / kSize;
      }
      label->runs.push_back(std::move(run));
    }
    book.labels_.emplace(std::pair(texts[i].text, texts[i].bold), std::move(label));
  }
  return book;
}

}  // namespace warpreel
