# The bundled artefacts, compiled into the binaries so they run from any directory.
add_library(comot_bundled_data STATIC)
target_include_directories(comot_bundled_data PUBLIC ${PROJECT_SOURCE_DIR})
comot_embed_file(comot_bundled_data ${CMAKE_CURRENT_SOURCE_DIR}/presets.json PresetsJson)
comot_embed_file(comot_bundled_data ${CMAKE_CURRENT_SOURCE_DIR}/platforms.json PlatformsJson)
# Produced by `make knowledge-base`, `make policy` and `make source-statistics`.
comot_embed_optional_file(comot_bundled_data ${CMAKE_CURRENT_SOURCE_DIR}/knowledge_base.json KnowledgeBaseJson)
comot_embed_optional_file(comot_bundled_data ${CMAKE_CURRENT_SOURCE_DIR}/comot_policy.json PolicyJson)
comot_embed_optional_file(comot_bundled_data ${CMAKE_CURRENT_SOURCE_DIR}/source_statistics.json SourceStatisticsJson)
