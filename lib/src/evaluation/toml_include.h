// toml++ for the evaluation layer (scenario files).
//
// The system toml++ is the compiled (shared-library) build; its CMake target adds
// -DTOML_HEADER_ONLY=0 -DTOML_SHARED_LIB=1. lib/CMakeLists.txt does not list tomlplusplus among
// the evaluation layer's dependencies (only the model layer's), so this layer compiles against
// the same configuration here and resolves the symbols from libtomlplusplus, which the model
// layer links (a static fdi_model carries it to every executable). When the target is added to
// the layer, its definitions take precedence and this block does nothing.
#pragma once

#ifndef TOML_HEADER_ONLY
#define TOML_HEADER_ONLY 0
#endif
#ifndef TOML_SHARED_LIB
#define TOML_SHARED_LIB 1
#endif
#include <toml++/toml.h>
