#pragma once
// The one place where soro includes Simbody.
//
// Debian's libSimTK is built without NDEBUG, and Simbody's headers change class layouts under
// NDEBUG: a translation unit compiled with -DNDEBUG that includes them disagrees with the library
// and crashes in realizeTopology (design.md, "Build trap"). Refuse to compile in that case rather
// than crash at run time. Numerics code that wants NDEBUG lives in plugin/mesh and plugin/fem,
// which never include this file.
#ifdef NDEBUG
#error "soro: Simbody headers must not be compiled with -DNDEBUG (Debian libSimTK is built without it)."
#endif
#include <Simbody.h>
