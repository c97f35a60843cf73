#pragma once
// cpp-httplib as Debian builds it (libcpp-httplib, pkg-config cpp-httplib): the compiled library
// is built with these options, and they change the layout of httplib::Request, so every
// translation unit that includes httplib.h must see the same ones.
//
// Include it after every other header: httplib.h includes <resolv.h>, whose `_res` macro breaks
// Eigen headers parsed after it (Eigen names a parameter `_res`).

#ifndef CPPHTTPLIB_OPENSSL_SUPPORT
#define CPPHTTPLIB_OPENSSL_SUPPORT
#endif
#ifndef CPPHTTPLIB_ZLIB_SUPPORT
#define CPPHTTPLIB_ZLIB_SUPPORT
#endif
#ifndef CPPHTTPLIB_BROTLI_SUPPORT
#define CPPHTTPLIB_BROTLI_SUPPORT
#endif
#include <httplib.h>
