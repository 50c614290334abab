# FindNettle: GNU Nettle (Debian 12 nettle-dev, 3.8); only its SHA-256 is used (io/sha256.cpp).
# Defines Nettle::Nettle and Nettle_FOUND. Installed beside cvrsplatConfig.cmake, which finds it
# the same way: cvrsplat::io is a static library, so its consumers link libnettle themselves.
include(${CMAKE_CURRENT_LIST_DIR}/PkgConfigLibrary.cmake)
cvrsplat_pkgconfig_library(Nettle MODULE nettle HEADER nettle/sha2.h LIBRARY nettle)
