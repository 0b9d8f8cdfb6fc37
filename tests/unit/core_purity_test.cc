// core/ is pure math (STYLE.md, core/CMakeLists.txt): Eigen and the standard
// library only. No file under core/ may include middleware, Protobuf, the
// engine or stream I/O, and its CMakeLists links Eigen only.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path kCore = fs::path(SWARM_SOURCE_DIR) / "core";

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(CorePurityTest, NoForbiddenIncludes) {
  const std::vector<std::string> forbidden{"fastdds", "fastrtps", "fastcdr", "google/protobuf", ".pb.h",
                                           "engine/", "dds/", "<iostream>", "<fstream>", "<thread>"};
  int files = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(kCore)) {
    const std::string ext = e.path().extension().string();
    if (ext != ".h" && ext != ".cc") continue;
    ++files;
    std::istringstream in(ReadFile(e.path()));
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      if (line.find("#include") == std::string::npos) continue;
      for (const std::string& f : forbidden) {
        EXPECT_EQ(line.find(f), std::string::npos) << e.path().filename().string() << ":" << n << ": " << line;
      }
      // Only Eigen, the standard library and core's own headers.
      const bool quoted = line.find('"') != std::string::npos;
      if (quoted) {
        EXPECT_NE(line.find("\"core/"), std::string::npos) << e.path().filename().string() << ":" << n;
      }
    }
  }
  EXPECT_GE(files, 28);  // every header and source of core/ was scanned
}

TEST(CorePurityTest, CMakeLinksEigenOnly) {
  const std::string cmake = ReadFile(kCore / "CMakeLists.txt");
  ASSERT_FALSE(cmake.empty());
  for (const char* f : {"protobuf", "fastrtps", "fastcdr", "swarm_proto", "swarm_engine", "GLOB"}) {
    // Mentions in comments are allowed; link lines are not.
    std::istringstream in(cmake);
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind("#", 0) == 0) continue;
      EXPECT_EQ(line.find(f), std::string::npos) << line;
    }
  }
}

}  // namespace
