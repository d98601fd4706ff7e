#pragma once
// The answers of `warpreel serve`'s API, apart from HTTP: the scene as JSON for the page's
// controls, the picture of a view, and the commands that reproduce it.
#include <string>

#include "render/drawlist.h"
#include "render/labels.h"
#include "serve/query.h"

namespace warpreel::serve {

/// The --set path of a stage: "stage.K" in scenes of [[stage]], "panel.P.stage.K" in panels.
std::string StagePath(bool panels_in_file, int panel, int stage);

/// Whether the scene's file writes [[panel]] (so stage paths need the panel) or [[stage]].
bool PanelsInFile(const std::string& scene_arg, const Scene& scene);

/// GET /api/scene: panels, stages with their times and parameters (values, valid ranges and a
/// slider range), the points, the view toggles, duration and frames.
std::string SceneJson(const Scene& scene, bool panels_in_file);

/// The picture of a view: the still of one stage, drawn as `warpreel stage` draws it (its panel
/// alone), or a frame of the animation as `warpreel render` draws it, its labels' math as math
/// says.
DrawList ViewDrawList(const Scene& scene, const ViewQuery& query, MathMode math = MathMode::Tex);

/// GET /api/command: {"render": the video at these settings, "still": this picture alone}.
std::string CommandJson(const std::string& scene_arg, const Scene& scene, const ViewQuery& query);

}  // namespace warpreel::serve
