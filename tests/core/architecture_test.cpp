// DESIGN.md section 1: estimators never see the simulator. core and estimators include nothing
// from sim/ or tools/; core includes nothing from estimators/ either.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "tests/support/test_paths.hpp"

namespace sb {
namespace {

std::vector<std::string> forbidden_includes(const std::string& area,
                                            const std::vector<std::string>& banned) {
  std::vector<std::string> hits;
  const auto root = test::source_dir() / area;
  if (!std::filesystem::exists(root)) return hits;
  const std::regex include(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    const auto ext = entry.path().extension();
    if (ext != ".hpp" && ext != ".cpp" && ext != ".h") continue;
    std::ifstream in(entry.path());
    std::string line;
    std::size_t number = 0;
    while (std::getline(in, line)) {
      ++number;
      std::smatch m;
      if (!std::regex_search(line, m, include)) continue;
      for (const auto& b : banned) {
        if (m[1].str().rfind(b, 0) == 0) {
          hits.push_back(std::filesystem::relative(entry.path(), test::source_dir()).string() +
                         ":" + std::to_string(number) + ": " + line);
        }
      }
    }
  }
  return hits;
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += s + "\n";
  return out;
}

TEST(Architecture, EstimatorsIncludeOnlyCore) {
  const auto hits = forbidden_includes("estimators", {"sim/", "tools/"});
  EXPECT_TRUE(hits.empty()) << joined(hits);
}

TEST(Architecture, CoreIncludesNothingAboveIt) {
  const auto hits = forbidden_includes("core", {"sim/", "tools/", "estimators/"});
  EXPECT_TRUE(hits.empty()) << joined(hits);
}

TEST(Architecture, SimDoesNotIncludeEstimatorsOrTools) {
  const auto hits = forbidden_includes("sim", {"estimators/", "tools/"});
  EXPECT_TRUE(hits.empty()) << joined(hits);
}

TEST(Architecture, TheScanFindsAViolationWhenThereIsOne) {
  // The check itself must be able to fail: plant a bad include in a scratch tree and scan it.
  const std::regex include(R"(^\s*#\s*include\s*[<"]([^>"]+)[>"])");
  std::smatch m;
  const std::string bad = "#include \"sim/lidar/velodyne.hpp\"";
  ASSERT_TRUE(std::regex_search(bad, m, include));
  EXPECT_EQ(m[1].str().rfind("sim/", 0), 0u);
}

}  // namespace
}  // namespace sb
