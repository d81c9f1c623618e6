# Warnings are errors for our own code only; third-party headers come in as SYSTEM includes.
# -Wrestrict is off: GCC 12 reports it falsely inside std::string's operator+ (GCC bug 105329).
function(comot_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                         -Wno-sign-conversion -Wno-restrict -Werror)
endfunction()

# Turns a data file into a C++ translation unit exposing `std::string_view <symbol>()`, so binaries
# carry their defaults (knowledge base, presets) and run from any directory.
function(comot_embed_file target input symbol)
  set(out "${CMAKE_CURRENT_BINARY_DIR}/embedded_${symbol}.cc")
  add_custom_command(
    OUTPUT "${out}"
    COMMAND ${CMAKE_COMMAND} -DINPUT=${input} -DOUTPUT=${out} -DSYMBOL=${symbol}
            -P "${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake"
    DEPENDS "${input}" "${PROJECT_SOURCE_DIR}/cmake/embed_file.cmake"
    COMMENT "Embedding ${input}")
  target_sources(${target} PRIVATE "${out}")
endfunction()

# Embeds an artefact that a fresh tree may not have yet (it is produced by a make target); without
# it the symbol is an empty view and the commands that need it say how to make it.
function(comot_embed_optional_file target input symbol)
  if(NOT EXISTS ${input})
    set(input ${CMAKE_CURRENT_BINARY_DIR}/missing_${symbol}.txt)
    file(WRITE ${input} "")
  endif()
  comot_embed_file(${target} ${input} ${symbol})
endfunction()
