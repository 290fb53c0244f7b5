// Scene parameters: the schema rejects what the contract says it must, naming file, key and range.
#include <gtest/gtest.h>

#include "cermet/io/errors.hpp"
#include "cermet/io/parameters.hpp"

using cermet::io::InputError;
using cermet::io::Parameters;
using cermet::io::ParameterSchema;

namespace {
ParameterSchema schema() {
  ParameterSchema s;
  s.real("specimen.width_um", 130.0, 0.0, 1e4, "um", "Specimen length", true);
  s.integer("structure.seed", 1, 0, 1000000, "Random seed");
  s.boolean("effects.plasticity", true, "J2 plasticity");
  s.choice("interface.kind", "narrow", {"narrow", "wide"}, "Interface model");
  s.real_list("study.values", "0.5, 1.0", 0.0, 10.0, "", "Sweep values");
  return s;
}

std::string error_of(const std::string& ini, const std::vector<std::string>& ov = {}) {
  try {
    Parameters::parse(schema(), ini, "scene.ini", ov);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Parameters, DefaultsAndValuesAndOverrides) {
  const auto p = Parameters::parse(schema(), "[specimen]\nwidth_um = 24  # comment\n", "scene.ini",
                                   {"structure.seed=7"});
  EXPECT_DOUBLE_EQ(p.real("specimen.width_um"), 24.0);
  EXPECT_EQ(p.integer("structure.seed"), 7);
  EXPECT_TRUE(p.boolean("effects.plasticity"));
  EXPECT_EQ(p.text("interface.kind"), "narrow");
  EXPECT_EQ(p.real_list("study.values"), (std::vector<double>{0.5, 1.0}));
  EXPECT_EQ(p.origin("specimen.width_um"), "scene.ini:2");
  EXPECT_EQ(p.origin("structure.seed"), "--set");
}

TEST(Parameters, OverrideBeatsFile) {
  const auto p =
      Parameters::parse(schema(), "[structure]\nseed = 3\n", "s.ini", {"structure.seed=9"});
  EXPECT_EQ(p.integer("structure.seed"), 9);
}

TEST(Parameters, UnknownKeyNamesFileKeyAndKnownKeys) {
  const std::string e = error_of("[specimen]\nwidht_um = 3\n");
  EXPECT_NE(e.find("scene.ini:2"), std::string::npos) << e;
  EXPECT_NE(e.find("specimen.widht_um"), std::string::npos) << e;
  EXPECT_NE(e.find("specimen.width_um"), std::string::npos) << e;  // the fix is named
}

TEST(Parameters, OutOfRangeNamesTheRange) {
  const std::string e = error_of("[specimen]\nwidth_um = -1\n");
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
  EXPECT_NE(e.find("(0, 10000]"), std::string::npos) << e;
}

TEST(Parameters, WrongTypes) {
  EXPECT_NE(error_of("[specimen]\nwidth_um = abc\n").find("not a number"), std::string::npos);
  EXPECT_NE(error_of("[structure]\nseed = 1.5\n").find("not an integer"), std::string::npos);
  EXPECT_NE(error_of("[effects]\nplasticity = maybe\n").find("not a boolean"), std::string::npos);
  EXPECT_NE(error_of("[interface]\nkind = thick\n").find("one of narrow, wide"), std::string::npos);
  EXPECT_NE(error_of("[study]\nvalues = 1, x\n").find("not a number"), std::string::npos);
  EXPECT_NE(error_of("", {"nodot"}).find("section.key=value"), std::string::npos);
}

TEST(Parameters, MalformedLinesAndDuplicates) {
  EXPECT_NE(error_of("[specimen\n").find("malformed section"), std::string::npos);
  EXPECT_NE(error_of("[specimen]\nwidth_um\n").find("key = value"), std::string::npos);
  EXPECT_NE(error_of("[specimen]\nwidth_um = 1\nwidth_um = 2\n").find("given twice"),
            std::string::npos);
}

TEST(Parameters, UnreadableFile) {
  try {
    Parameters::load(schema(), "/nonexistent/scene.ini", {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.ini"), std::string::npos);
  }
}

TEST(Parameters, ResolvedIniReproducesValues) {
  const auto p = Parameters::parse(schema(), "[specimen]\nwidth_um = 24\n", "scene.ini");
  const auto q = Parameters::parse(schema(), p.to_ini(), "again.ini");
  EXPECT_EQ(p.canonical({}), q.canonical({}));
}

TEST(Parameters, AMisspelledKeyOrSectionGetsTheNearestSuggested) {
  // One letter swapped: edit distance 2, within the third of the word a typo may change.
  EXPECT_NE(error_of("[specimen]\nwidht_um = 3\n").find("did you mean specimen.width_um?"),
            std::string::npos);
  EXPECT_NE(error_of("[specimn]\nwidth_um = 3\n").find("did you mean [specimen]?"),
            std::string::npos);
  // Nothing near: no suggestion, rather than a wrong one.
  EXPECT_EQ(error_of("[specimen]\ncolour = 3\n").find("did you mean"), std::string::npos);
}

TEST(Parameters, AByteOrderMarkIsNotPartOfLineOne) {
  const auto p =
      Parameters::parse(schema(), "\xEF\xBB\xBF[specimen]\nwidth_um = 24\n", "s.ini", {});
  EXPECT_DOUBLE_EQ(p.real("specimen.width_um"), 24.0);
}

TEST(Parameters, SubnormalsAreNumbersAndOverflowIsOutOfRange) {
  // 4.9e-324 is the smallest subnormal double: strtod flags ERANGE but returns it exactly.
  const auto p = Parameters::parse(schema(), "[specimen]\nwidth_um = 4.9e-324\n", "s.ini", {});
  EXPECT_EQ(p.real("specimen.width_um"), 4.9e-324);
  const std::string big = error_of("[specimen]\nwidth_um = 1e999\n");
  EXPECT_NE(big.find("1e999 is out of range"), std::string::npos) << big;
  const std::string huge_int = error_of("[structure]\nseed = 99999999999999999999\n");
  EXPECT_NE(huge_int.find("is out of range"), std::string::npos) << huge_int;
}

TEST(Messages, ControlBytesAreEscapedAndLongPartsElided) {
  using cermet::io::printable;
  EXPECT_EQ(printable("a\nb\tc\x1b[0m\x7f", 100), "a\\nb\\tc\\x1B[0m\\x7F");
  EXPECT_EQ(printable("\xC2\xB5m \xFF", 100), "\xC2\xB5m \\xFF");  // µm kept, a stray byte escaped
  const std::string e = error_of("[specimen]\nwidth_um = " + std::string(1 << 20, '7') + "x\n");
  // The whole message stays a short line; the start (the value) and the end (what is wrong) stay.
  EXPECT_LT(e.size(), cermet::io::kMaxMessageBytes) << e.size();
  EXPECT_NE(e.find("is not a number"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
}
