# dodeca_server: the HTTP server on Debian's libcpp-httplib-dev.
#
# Debian builds cpp-httplib 0.11.4 as a compiled library (libcpp-httplib.so, the header only
# declares) with TLS, gzip and brotli enabled, and its pkg-config file passes the matching
# -DCPPHTTPLIB_OPENSSL_SUPPORT -DCPPHTTPLIB_ZLIB_SUPPORT -DCPPHTTPLIB_BROTLI_SUPPORT. Those defines
# change the layout of httplib's classes, so they must be the library's: they cannot be turned off
# here, and the header then includes OpenSSL, zlib and brotli headers (libssl-dev, zlib1g-dev,
# libbrotli-dev). The server uses plain HTTP on loopback only; no TLS class is used.
dodeca_find_pkg(DODECA_HTTPLIB cpp-httplib>=0.11)
target_link_libraries(${DODECA_TARGET} PRIVATE PkgConfig::DODECA_HTTPLIB)
# The page built by web/CMakeLists.txt, the default of `dodeca serve --web-dir`.
target_compile_definitions(${DODECA_TARGET} PRIVATE DODECA_DEFAULT_WEB_DIR="${PROJECT_BINARY_DIR}/designer")
