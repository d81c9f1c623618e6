# The bundled artefacts, compiled into the binaries so they run from any directory.
add_library(comot_bundled_data STATIC)
target_include_directories(comot_bundled_data PUBLIC ${PROJECT_SOURCE_DIR})
comot_embed_file(comot_bundled_data ${CMAKE_CURRENT_SOURCE_DIR}/presets.json PresetsJson)
# The knowledge base is produced by `make knowledge-base`; a tree without one still builds, and the
# commands that need it say how to make it.
set(kb ${CMAKE_CURRENT_SOURCE_DIR}/knowledge_base.json)
if(NOT EXISTS ${kb})
  set(kb ${CMAKE_CURRENT_BINARY_DIR}/no_knowledge_base.json)
  file(WRITE ${kb} "")
endif()
comot_embed_file(comot_bundled_data ${kb} KnowledgeBaseJson)
# Likewise the CoMoT policy, produced by `make policy`.
set(policy ${CMAKE_CURRENT_SOURCE_DIR}/comot_policy.json)
if(NOT EXISTS ${policy})
  set(policy ${CMAKE_CURRENT_BINARY_DIR}/no_comot_policy.json)
  file(WRITE ${policy} "")
endif()
comot_embed_file(comot_bundled_data ${policy} PolicyJson)
