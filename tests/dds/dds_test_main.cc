// main of dds_test. Two modes:
//   dds_test [gtest flags]        run the tests
//   dds_test --writer-child DOMAIN TOPIC IDS STEPS
//                                 the publishing side of the two-process
//                                 exchange test (exchange_test.cc), spawned
//                                 by the test itself; exit code 0 on success.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <string>

#include <fastrtps/xmlparser/XMLProfileManager.h>

namespace swarm {
namespace dds {
namespace test {
int RunWriterChild(int argc, char** argv);  // exchange_test.cc
}  // namespace test
}  // namespace dds
}  // namespace swarm

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--writer-child") == 0) {
    return swarm::dds::test::RunWriterChild(argc, argv);
  }
  // Two participants of one process would otherwise bypass the transports
  // (Fast DDS intraprocess delivery); the tests are about the transports.
  eprosima::fastrtps::LibrarySettingsAttributes settings;
  settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);

  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
