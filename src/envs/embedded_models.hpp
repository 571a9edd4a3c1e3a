#pragma once
// MJCF models compiled into the binary (generated from src/envs/models/*.xml).

namespace saferl::envs {
struct EmbeddedModel {
  const char* file_name;
  const char* text;
};
extern const EmbeddedModel kEmbeddedModels[];
extern const int kEmbeddedModelCount;
}  // namespace saferl::envs
