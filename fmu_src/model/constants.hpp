// Mathematical constants (M_PI is not standard C++: MSVC and mingw-w64 in strict C++17 lack it).
#pragma once

namespace orbiflex {

inline constexpr double kPi = 3.14159265358979323846;

}  // namespace orbiflex
