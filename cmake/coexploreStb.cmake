# stb has no CMake package: Debian's libstb-dev ships the headers in
# include/stb and the implementations (stb_image, stb_image_write, ...) in
# libstb. This makes the imported target coexplore::stb from them. It is used
# by the build (cmake/Dependencies.cmake) and installed beside
# coexploreConfig.cmake, which includes it for every project linking the
# installed libraries (io and sim link coexplore::stb).
if(NOT TARGET coexplore::stb)
  find_path(COEXPLORE_STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb)
  find_library(COEXPLORE_STB_LIBRARY stb)
  if(COEXPLORE_STB_INCLUDE_DIR AND COEXPLORE_STB_LIBRARY)
    add_library(coexplore::stb UNKNOWN IMPORTED)
    set_target_properties(coexplore::stb PROPERTIES
      IMPORTED_LOCATION "${COEXPLORE_STB_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${COEXPLORE_STB_INCLUDE_DIR}")
  endif()
endif()
