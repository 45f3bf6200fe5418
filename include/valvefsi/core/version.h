#ifndef valvefsi_core_version_h
#define valvefsi_core_version_h

namespace valvefsi
{
  inline constexpr const char *version_string = "0.1.0";
}

#endif
