// SUMO's command line merged from ecodrive's options and the user's (sumo_args.hpp), the .sumocfg reader
// (sumo_config.hpp) and the ego's vType and id from the scenario's files (ego_setup.hpp). No SUMO runs.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <pugixml.hpp>

#include "cosim/runner/ego_setup.hpp"
#include "cosim/runner/scenario.hpp"
#include "cosim/runner/sumo_args.hpp"
#include "cosim/runner/sumo_config.hpp"

namespace fs = std::filesystem;
using namespace eco::cosim;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("ecodrive-test-sumo-args-" + std::to_string(getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p.string();
}

}  // namespace

TEST(SumoArgs, TheLaterOptionReplacesTheEarlierOfTheSameName) {
  const std::vector<std::string> ours = {"-c",  "a.sumocfg",     "--seed", "42", "--step-length",
                                         "0.1", "--no-step-log", "true"};
  const std::vector<std::string> theirs = {"--step-length", "1", "--seed=7", "--no-warnings"};
  const std::vector<std::string> want = {"--configuration-file", "a.sumocfg", "--seed",       "7", "--step-length", "1",
                                         "--no-step-log",        "true",      "--no-warnings"};
  EXPECT_EQ(mergeSumoArgs(ours, theirs), want);
}

TEST(SumoArgs, RepeatedUserOptionKeepsItsLastValueAndNegativeNumbersAreValues) {
  const std::vector<std::string> want = {"--begin", "-5", "--end", "9"};
  EXPECT_EQ(mergeSumoArgs({}, {"--begin", "3", "--end", "9", "-b", "-5"}), want);
}

TEST(SumoArgs, FileListsAreTakenOutAndSplit) {
  std::vector<SumoOption> o = parseSumoArgs({"--additional-files=x.xml, y.xml", "--step-length", "1", "-a", "z.xml"});
  EXPECT_EQ(takeFileList(&o, "additional-files"), (std::vector<std::string>{"x.xml", "y.xml", "z.xml"}));
  ASSERT_EQ(o.size(), 1u);
  EXPECT_EQ(lastValue(o, "step-length"), "1");
  EXPECT_THROW(parseSumoArgs({"extra.add.xml"}), std::invalid_argument);
}

TEST(SumoArgs, AFileWhosePathHasACommaIsNamedNotSplitBySumo) {
  EXPECT_EQ(joinFileList({"a/x.xml", "b/y.xml"}), "a/x.xml,b/y.xml");
  try {
    joinFileList({"a/x.xml", "out/grid-35,26/ego.add.xml"});
    FAIL() << "a comma in a path went through";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("out/grid-35,26/ego.add.xml"), std::string::npos) << e.what();
  }
}

TEST(SumoConfig, ReadsOptionsInAndOutsideSectionsAndResolvesFiles) {
  const fs::path d = scratch("cfg");
  const std::string cfg = write(d / "my.sumocfg", R"(<configuration>
    <input><net-file value="n.net.xml"/><additional-files value="a.xml,sub/b.xml"/></input>
    <begin value="30"/>
  </configuration>)");
  const SumoConfigFile c = readSumoConfig(cfg);
  EXPECT_EQ(c.files("additional-files"),
            (std::vector<std::string>{(d / "a.xml").string(), (d / "sub/b.xml").string()}));
  EXPECT_DOUBLE_EQ(c.number("begin", 0.0), 30.0);
  EXPECT_DOUBLE_EQ(c.number("step-length", 1.0), 1.0);
  EXPECT_TRUE(c.files("route-files").empty());
  write(d / "bad.sumocfg", "<configuration><input>");
  EXPECT_THROW(readSumoConfig((d / "bad.sumocfg").string()), ScenarioError);
}

TEST(EgoSetup, ScenarioWithoutEgoTypeGetsTheBuiltInCarAndDpMpcItsKraussCopy) {
  const fs::path d = scratch("builtin");
  const std::string rou = write(d / "r.rou.xml", R"(<routes><vType id="car" length="4.5"/>
    <flow id="f" type="car" begin="0" end="10" period="5" from="A" to="B"/></routes>)");
  EgoRequest req;
  const EgoSetup plain = setupEgo({rou}, req, d);
  EXPECT_EQ(plain.type_id, kBuiltInEgoType);
  ASSERT_EQ(plain.additional_files.size(), 1u);
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_file(plain.additional_files[0].c_str()));
  EXPECT_STREQ(doc.child("additional").child("vType").attribute("carFollowModel").value(), "EIDM");

  req.commanded = true;
  const EgoSetup cmd = setupEgo({rou}, req, d);
  EXPECT_EQ(cmd.type_id, "ecodrive_ego_commanded");
  ASSERT_TRUE(doc.load_file(cmd.additional_files.at(0).c_str()));
  const pugi::xml_node t = doc.child("additional").child("vType");
  EXPECT_STREQ(t.attribute("carFollowModel").value(), "Krauss");
  EXPECT_STREQ(t.attribute("vClass").value(), "passenger");
  EXPECT_FALSE(t.attribute("sigmaerror"));  // EIDM's own attribute dropped
}

TEST(EgoSetup, UsersTypeIsCopiedAndBadIdsOrTypesAreNamed) {
  const fs::path d = scratch("user");
  const std::string rou = write(d / "r.rou.xml", R"(<routes><vType id="mine" length="4.2" lcStrategic="2" sigma="0.5"/>
    <vehicle id="ego" type="mine" depart="0"><route edges="A B"/></vehicle>
    <flow id="f" type="mine" begin="0" end="10" period="5" from="A" to="B"/></routes>)");
  EgoRequest req;
  req.ego_id = "probe";
  req.ego_type = "mine";
  req.commanded = true;
  const EgoSetup s = setupEgo({rou}, req, d);
  EXPECT_EQ(s.type_id, "ecodrive_mine_commanded");
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_file(s.additional_files.at(0).c_str()));
  const pugi::xml_node t = doc.child("additional").child("vType");
  EXPECT_STREQ(t.attribute("length").value(), "4.2");
  EXPECT_STREQ(t.attribute("lcStrategic").value(), "2");
  EXPECT_STREQ(t.attribute("sigma").value(), "0");

  req.ego_id = "ego";
  EXPECT_THROW(setupEgo({rou}, req, d), ScenarioError);
  req.ego_id = "f.3";
  EXPECT_THROW(setupEgo({rou}, req, d), ScenarioError);
  req.ego_id = "probe";
  req.ego_type = "truck";
  try {
    setupEgo({rou}, req, d);
    FAIL() << "a missing vType must throw";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("--ego-type truck: no vType"), std::string::npos) << e.what();
  }
  req.ego_type = "DEFAULT_VEHTYPE";
  EXPECT_EQ(setupEgo({rou}, req, d).type_id, "ecodrive_DEFAULT_VEHTYPE_commanded");
}

// A directory or a device where the scenario names a file: pugixml alone would try to allocate the
// directory's reported size (an allocation failure, an abort under AddressSanitizer) or read a device as an
// empty document; each is refused naming the path and what was expected.
TEST(ScenarioFiles, DirectoryOrDeviceAsConfigurationRouteOrAdditionalFileIsNamed) {
  const fs::path d = scratch("dir_as_file");
  const auto expectError = [](const auto& call, const std::string& wanted) {
    try {
      call();
      FAIL() << "expected an error containing: " << wanted;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(wanted), std::string::npos) << e.what();
    }
  };
  expectError([&] { readSumoConfig(d.string()); }, d.string() + ": is a directory, expected a SUMO configuration");
  expectError([&] { readSumoConfig("/dev/zero"); }, "/dev/zero: not a regular file");

  const SumoConfigFile c = readSumoConfig(write(d / "s.sumocfg", R"(<configuration><input>
      <route-files value="."/><additional-files value="/dev/zero"/></input></configuration>)"));
  EgoRequest req;
  expectError([&] { setupEgo(c.files("route-files"), req, d / "out"); },
              ": is a directory, expected a SUMO route or additional file (named by the .sumocfg or --sumo-arg)");
  expectError([&] { setupEgo(c.files("additional-files"), req, d / "out"); }, "/dev/zero: not a regular file");
  EXPECT_FALSE(fs::exists(d / "out"));  // nothing written before the scenario's files were read
}
