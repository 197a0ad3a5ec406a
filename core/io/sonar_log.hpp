// A recorded sonar log of any of the three formats the readers take (docs/sonar-logs.md): an
// Oculus ping log, an ARIS recording or an image-folder log, told apart by the path alone.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/types/sonar_frame.hpp"
#include "core/types/sonar_ping.hpp"

namespace sb::io {

enum class SonarLogFormat { kOculus, kAris, kImageFolder };

// "Oculus ping log", "ARIS recording" or "image-folder log", for messages and summaries.
std::string sonar_log_format_name(SonarLogFormat format);

// A folder is an image-folder log, a file named .aris (in any case: Windows tools write .ARIS as
// well) an ARIS recording, any other file an Oculus ping log (the sonar's messages carry no
// extension of their own). Throws InputError naming the path when nothing is there.
SonarLogFormat sonar_log_format(const std::filesystem::path& path);

// Every ping of the log, in log order, by the reader of its format (read_oculus_file, read_aris or
// read_sonar_image_log), with the stamps and indices that reader gives. Throws that reader's
// InputError, or sonar_log_format's.
std::vector<SonarPing> read_sonar_log(const std::filesystem::path& path);

// The same pings as frames: an image-folder log's keep the navigation and labels of its
// frames.csv; an Oculus or ARIS log's frames have neither (the formats hold none).
std::vector<SonarFrame> read_sonar_log_frames(const std::filesystem::path& path);

}  // namespace sb::io
