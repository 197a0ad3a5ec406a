#include "core/io/sonar_log.hpp"

#include <algorithm>
#include <cctype>
#include <system_error>
#include <utility>

#include "core/error.hpp"
#include "core/io/aris.hpp"
#include "core/io/oculus.hpp"
#include "core/io/sonar_image_log.hpp"

namespace sb::io {

std::string sonar_log_format_name(SonarLogFormat format) {
  switch (format) {
    case SonarLogFormat::kOculus:
      return "Oculus ping log";
    case SonarLogFormat::kAris:
      return "ARIS recording";
    case SonarLogFormat::kImageFolder:
      return "image-folder log";
  }
  return "sonar log";
}

SonarLogFormat sonar_log_format(const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (status.type() == std::filesystem::file_type::not_found) {
    throw InputError::in_file(path.string(),
                              "no such file or folder; expected a sonar log: an Oculus ping log, "
                              "an .aris recording or an image-folder log (docs/sonar-logs.md)");
  }
  if (std::filesystem::is_directory(status)) return SonarLogFormat::kImageFolder;
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".aris" ? SonarLogFormat::kAris : SonarLogFormat::kOculus;
}

std::vector<SonarFrame> read_sonar_log_frames(const std::filesystem::path& path) {
  std::vector<SonarFrame> frames;
  const auto add = [&frames](SonarPing&& ping) {
    frames.emplace_back();
    frames.back().ping = std::move(ping);
  };
  switch (sonar_log_format(path)) {
    case SonarLogFormat::kImageFolder:
      frames = read_sonar_image_log(path);
      break;
    case SonarLogFormat::kAris:
      for (auto& p : read_aris(path).frames) add(std::move(p));
      break;
    case SonarLogFormat::kOculus:
      for (auto& p : read_oculus_file(path)) add(std::move(p.ping));
      break;
  }
  return frames;
}

std::vector<SonarPing> read_sonar_log(const std::filesystem::path& path) {
  std::vector<SonarPing> pings;
  for (auto& f : read_sonar_log_frames(path)) pings.push_back(std::move(f.ping));
  return pings;
}

}  // namespace sb::io
