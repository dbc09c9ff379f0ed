# Helpers that give every tauex target the same warnings, sanitizers and layout.

set(TAUEX_WARNING_FLAGS -Wall -Wextra -Wpedantic -Wshadow=local -Wnon-virtual-dtor)
if(TAUEX_WARNINGS_AS_ERRORS)
  list(APPEND TAUEX_WARNING_FLAGS -Werror)
endif()

# tauex_apply_options(TARGET): warnings and sanitizers shared by every target of the project.
function(tauex_apply_options target)
  target_compile_options(${target} PRIVATE ${TAUEX_WARNING_FLAGS})
  if(TAUEX_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# tauex_add_module(NAME SOURCES ... DEPENDS ...): one engine module as library tauex::NAME,
# public headers in engine/include/tauex/NAME, sources and private headers in engine/src/NAME.
function(tauex_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  add_library(tauex_${name} STATIC ${ARG_SOURCES})
  add_library(tauex::${name} ALIAS tauex_${name})
  target_include_directories(tauex_${name}
    PUBLIC ${PROJECT_SOURCE_DIR}/engine/include
    PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
  target_link_libraries(tauex_${name} PUBLIC ${ARG_DEPENDS} PRIVATE ${ARG_PRIVATE_DEPENDS})
  tauex_apply_options(tauex_${name})
  if(TAUEX_SANITIZE)
    target_link_options(tauex_${name} INTERFACE -fsanitize=address,undefined)
  endif()
endfunction()
