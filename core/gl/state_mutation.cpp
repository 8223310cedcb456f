// The executor's mutation hooks: the installed hooks and the two rewrites the executor asks for.
#include "core/gl/state_mutation.h"

#include <utility>

namespace mpshade::gl {

namespace {
StateMutationHooks& installed() {
  static StateMutationHooks hooks;
  return hooks;
}
}  // namespace

StateMutationHooks set_state_mutation_hooks(StateMutationHooks hooks) {
  return std::exchange(installed(), std::move(hooks));
}

const pass::PassState& state_sent_to_gl(const pass::PassState& requested, pass::PassState& rewritten) {
  if (!installed().state) return requested;
  rewritten = requested;
  installed().state(rewritten);
  return rewritten;
}

bool fragment_clamp_sent_to_gl(bool requested) {
  if (!installed().fragment_clamp) return requested;
  installed().fragment_clamp(requested);
  return requested;
}

}  // namespace mpshade::gl
