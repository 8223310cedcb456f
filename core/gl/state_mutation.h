// Test-only hooks of the GL executor for the mutation-score harness (conformance/mutation): rewrite the values
// the executor passes to GL for a pass's fixed-function state and for fragment clamping, leaving the pass list
// (and so the pass simulator) untouched. Nothing is set in the product: each call tests one empty std::function.
#pragma once

#include <functional>

#include "core/pass/pass.h"

namespace mpshade::gl {

struct StateMutationHooks {
  std::function<void(pass::PassState& state)> state;  // what apply_state sends to glBlendFunc, glStencilOp, …
  std::function<void(bool& clamp)> fragment_clamp;    // what glClampColor(GL_CLAMP_FRAGMENT_COLOR) gets
};

// Installs the hooks (empty members: none), returning the ones they replace.
StateMutationHooks set_state_mutation_hooks(StateMutationHooks hooks);

// The state to send to GL: `requested` itself without a hook, else the hook's rewrite of it, kept in `rewritten`.
const pass::PassState& state_sent_to_gl(const pass::PassState& requested, pass::PassState& rewritten);
// The fragment clamping to send to GL.
bool fragment_clamp_sent_to_gl(bool requested);

}  // namespace mpshade::gl
