#pragma once
// Everything the kernel headers (interpolator_entries.hpp and what it includes) take from
// outside themselves. A kernel translation unit includes this before its `#pragma GCC target`,
// so that no library code is compiled for a wider target than the baseline: inline library
// functions compiled there could be emitted and then shared with baseline code by the linker.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include "fast_math.hpp"
#include "interpolator_data.hpp"
#include "tables/bridge_table.hpp"
#include "tables/field_mask.hpp"
#include "tables/fields.hpp"
#include "tables/interpolator.hpp"
