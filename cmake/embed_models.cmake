# Writes a C++ source holding the MJCF files given in MODELS (|-separated) as string literals, so
# that the binary needs no files at run time. Run with cmake -P (OUTPUT, MODELS defined).
string(REPLACE "|" ";" MODELS "${MODELS}")
set(body "")
set(count 0)
foreach(model IN LISTS MODELS)
  get_filename_component(name "${model}" NAME)
  file(READ "${model}" text)
  string(APPEND body "  {\"${name}\", R\"saferl_mjcf(${text})saferl_mjcf\"},\n")
  math(EXPR count "${count} + 1")
endforeach()
file(WRITE "${OUTPUT}.tmp" "// generated from src/envs/models by cmake/embed_models.cmake: do not edit\n"
  "#include \"envs/embedded_models.hpp\"\n\nnamespace saferl::envs {\n"
  "const EmbeddedModel kEmbeddedModels[] = {\n${body}};\n"
  "const int kEmbeddedModelCount = ${count};\n}  // namespace saferl::envs\n")
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
