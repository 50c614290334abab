# FindLibdeflate: libdeflate (Debian 12 libdeflate-dev, 1.14), the PNG encoder's DEFLATE
# (io/png_encode.cpp). Defines Libdeflate::Libdeflate and Libdeflate_FOUND. Installed beside
# cvrsplatConfig.cmake, which finds it the same way: cvrsplat::io is a static library, so its
# consumers link libdeflate themselves.
include(${CMAKE_CURRENT_LIST_DIR}/PkgConfigLibrary.cmake)
cvrsplat_pkgconfig_library(Libdeflate MODULE libdeflate HEADER libdeflate.h LIBRARY deflate)
