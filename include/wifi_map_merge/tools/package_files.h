// Files the package ships (config/, maps/) as the running executable finds them: installed, an
// executable PREFIX/lib/wifi_map_merge/X finds PREFIX/share/wifi_map_merge/<relative>; in a
// devel space (which has no copy of them) the source tree's file given at build time.
#pragma once

#include <filesystem>
#include <string>

namespace wifi_map_merge
{
namespace tools
{
inline std::string packageFile(const std::string& relative, const std::string& source_file)
{
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::path executable = fs::read_symlink("/proc/self/exe", error);
  if (!error)
  {
    const fs::path prefix = executable.parent_path().parent_path().parent_path();
    const fs::path installed = prefix / "share" / "wifi_map_merge" / relative;
    if (fs::exists(installed, error)) return installed.string();
  }
  return source_file;
}

}  // namespace tools
}  // namespace wifi_map_merge
