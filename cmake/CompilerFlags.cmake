# Warnings and sanitizer switches shared by every target (via cvrsplat_flags).
add_library(cvrsplat_flags INTERFACE)
target_compile_options(cvrsplat_flags INTERFACE -Wall -Wextra -Wpedantic)
target_compile_definitions(cvrsplat_flags INTERFACE
  CVRSPLAT_VERSION="${PROJECT_VERSION}")
if(CVRSPLAT_FORCE_SCALAR)
  target_compile_definitions(cvrsplat_flags INTERFACE CVRSPLAT_FORCE_SCALAR=1)
endif()
if(CVRSPLAT_SANITIZE)
  target_compile_options(cvrsplat_flags INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
  target_link_options(cvrsplat_flags INTERFACE -fsanitize=address,undefined)
endif()
if(CVRSPLAT_TSAN)
  target_compile_options(cvrsplat_flags INTERFACE -fsanitize=thread -g)
  target_link_options(cvrsplat_flags INTERFACE -fsanitize=thread)
endif()
