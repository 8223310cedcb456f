// The lights a lighting pass sums (see pass.h, LightSelection): one definition for the executor and the
// pass simulator.
#include <algorithm>

#include "core/pass/pass.h"

namespace mpshade::pass {

std::vector<scene::Light> selected_lights(LightingTerm term, const LightSelection& selection,
                                          const std::vector<scene::Light>& scene_lights) {
  std::vector<scene::Light> chosen;
  int number = 0;  // among the lights of the term's kind
  for (const scene::Light& light : scene_lights) {
    bool ambient = light.kind == scene::LightKind::ambient;
    if (ambient != (term == LightingTerm::ambient)) continue;
    bool wanted = !selection.lights ||
                  std::find(selection.lights->begin(), selection.lights->end(), number) != selection.lights->end();
    ++number;
    if (!wanted) continue;
    scene::Light used = light;
    if (selection.colour) {
      used.colour = {(*selection.colour)[0], (*selection.colour)[1], (*selection.colour)[2]};
      used.intensity = 1;
    }
    chosen.push_back(used);
  }
  return chosen;
}

}  // namespace mpshade::pass
