// The command line of every verb, and the mistakes that must be refused with a clear message.
#include <gtest/gtest.h>

#include "options.h"

namespace kerf::client {
namespace {

Command parse(std::vector<std::string> args, std::optional<std::string> env = std::nullopt) {
  return parse_command_line(args, std::move(env));
}

// The message of the CommandLineError that `args` raise.
std::string error_of(std::vector<std::string> args) {
  try {
    parse(std::move(args));
  } catch (const CommandLineError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no error";
  return {};
}

TEST(Options, ServerFromFlagThenEnvironmentThenDefault) {
  EXPECT_EQ(parse({"list"}).server, "127.0.0.1:50051");
  EXPECT_EQ(parse({"list"}, "lab:6000").server, "lab:6000");
  EXPECT_EQ(parse({"list"}, "").server, "127.0.0.1:50051");
  EXPECT_EQ(parse({"--server", "h:1", "list"}, "lab:6000").server, "h:1");
  EXPECT_EQ(parse({"--server=h:2", "list"}).server, "h:2");
  EXPECT_NE(error_of({"--server"}).find("--server needs HOST:PORT"), std::string::npos);
  EXPECT_EQ(parse({"list", "--server", "h:3"}).server, "h:3");
  EXPECT_EQ(parse({"watch", "j", "--server=h:4"}).server, "h:4");
}

TEST(Options, HelpNeedsNoArguments) {
  const Command top = parse({"--help"});
  EXPECT_TRUE(top.help);
  EXPECT_FALSE(top.verb);
  const Command verb = parse({"submit", "--help"});
  EXPECT_TRUE(verb.help);
  EXPECT_EQ(verb.verb, Verb::kSubmit);
  EXPECT_TRUE(parse({"download", "-h"}).help);
  const Command word = parse({"help", "query"});
  EXPECT_TRUE(word.help);
  EXPECT_EQ(word.verb, Verb::kQuery);
  EXPECT_TRUE(parse({"help"}).help);
}

TEST(Options, SubmitTakesEveryOption) {
  const Command c = parse({"submit", "scene.json", "--set", "wire.speed_m_per_s=5",
                           "--set=grains.count=10", "--watch", "--json", "--no-cache",
                           "--priority", "-3", "--label", "study=speed", "--label=rep=1",
                           "--snapshots", "1e-6"});
  ASSERT_EQ(c.verb, Verb::kSubmit);
  EXPECT_EQ(c.submit.scene_path, "scene.json");
  EXPECT_EQ(c.submit.overrides,
            (std::vector<std::string>{"wire.speed_m_per_s=5", "grains.count=10"}));
  EXPECT_TRUE(c.submit.watch);
  EXPECT_TRUE(c.submit.skip_cache);
  EXPECT_EQ(c.format, OutputFormat::kJson);
  EXPECT_EQ(c.submit.priority, -3);
  EXPECT_EQ(c.submit.labels.at("study"), "speed");
  EXPECT_EQ(c.submit.labels.at("rep"), "1");
  EXPECT_EQ(c.submit.snapshot_interval_s, 1e-6);
}

TEST(Options, SubmitDefaultsAndStandardInput) {
  const Command c = parse({"submit", "-"});
  EXPECT_EQ(c.submit.scene_path, "-");
  EXPECT_FALSE(c.submit.watch);
  EXPECT_FALSE(c.submit.skip_cache);
  EXPECT_EQ(c.submit.priority, 0);
  EXPECT_EQ(c.submit.snapshot_interval_s, 0.0);
  EXPECT_EQ(c.format, OutputFormat::kText);
  // Options may come before the positional, and `--` ends them.
  EXPECT_EQ(parse({"submit", "--watch", "a.json"}).submit.scene_path, "a.json");
  EXPECT_EQ(parse({"submit", "--", "--odd.json"}).submit.scene_path, "--odd.json");
}

TEST(Options, SubmitRefusesBadInput) {
  EXPECT_NE(error_of({"submit"}).find("missing SCENE.json"), std::string::npos);
  EXPECT_NE(error_of({"submit", "a.json", "b.json"}).find("unexpected argument 'b.json'"),
            std::string::npos);
  EXPECT_NE(error_of({"submit", "a.json", "--set", "novalue"}).find("must read key=value"),
            std::string::npos);
  EXPECT_NE(error_of({"submit", "a.json", "--set", "=5"}).find("key before '=' is empty"),
            std::string::npos);
  EXPECT_NE(error_of({"submit", "a.json", "--set"}).find("--set needs a value"), std::string::npos);
  EXPECT_NE(error_of({"submit", "a.json", "--priority", "high"}).find("not an integer"),
            std::string::npos);
  EXPECT_NE(error_of({"submit", "a.json", "--priority", "99999999999"}).find("out of range"),
            std::string::npos);
  EXPECT_NE(error_of({"submit", "a.json", "--snapshots", "-1"}).find("must be >= 0"),
            std::string::npos);
  EXPECT_NE(error_of({"submit", "a.json", "--snapshots", "nan"}).find("not a finite number"),
            std::string::npos);
  EXPECT_NE(error_of({"submit", "a.json", "--label", "a=1", "--label", "a=2"}).find("given twice"),
            std::string::npos);
  EXPECT_NE(error_of({"submit", "a.json", "--watch=yes"}).find("--watch takes no value"),
            std::string::npos);
  EXPECT_NE(error_of({"submit", "a.json", "--csv"}).find("unknown option '--csv'"),
            std::string::npos);
}

TEST(Options, ErrorsNameTheirVerb) {
  try {
    parse({"list", "--frobnicate"});
    FAIL();
  } catch (const CommandLineError& error) {
    EXPECT_EQ(error.verb(), Verb::kList);
    EXPECT_STREQ(error.what(), "unknown option '--frobnicate'");
  }
  try {
    parse({"frobnicate"});
    FAIL();
  } catch (const CommandLineError& error) {
    EXPECT_FALSE(error.verb());
    EXPECT_STREQ(error.what(), "unknown verb 'frobnicate'");
  }
  EXPECT_EQ(error_of({}), "missing verb");
  EXPECT_EQ(error_of({"--verbose", "list"}), "unknown option '--verbose'");
}

TEST(Options, JobVerbsTakeOneJob) {
  for (const std::string verb : {"watch", "result", "cancel", "download"}) {
    const Command c = parse({verb, "job-17"});
    EXPECT_EQ(c.verb, verb_from_name(verb));
    EXPECT_EQ(c.job_id, "job-17");
    EXPECT_NE(error_of({verb}).find("missing JOB"), std::string::npos) << verb;
    EXPECT_NE(error_of({verb, "a", "b"}).find("unexpected argument 'b'"), std::string::npos);
    EXPECT_NE(error_of({verb, ""}).find("JOB is empty"), std::string::npos);
  }
  EXPECT_EQ(parse({"watch", "j", "--json"}).format, OutputFormat::kJson);
  EXPECT_EQ(parse({"result", "--json", "j"}).format, OutputFormat::kJson);
  EXPECT_NE(error_of({"cancel", "j", "--json"}).find("unknown option"), std::string::npos);
}

TEST(Options, DownloadDefaultsToJobDotH5) {
  EXPECT_EQ(parse({"download", "abc"}).out_path, "abc.h5");
  EXPECT_EQ(parse({"download", "abc", "--out", "/tmp/r.h5"}).out_path, "/tmp/r.h5");
  EXPECT_EQ(parse({"download", "--out=x.h5", "abc"}).out_path, "x.h5");
  EXPECT_NE(error_of({"download", "abc", "--out="}).find("--out needs a file name"),
            std::string::npos);
}

TEST(Options, ListFilters) {
  const Command c = parse({"list", "--state", "running", "--state=QUEUED", "--label", "a=b",
                           "--limit", "5", "--json"});
  ASSERT_EQ(c.verb, Verb::kList);
  EXPECT_EQ(c.list.states, (std::vector<kerf::v1::JobState::Value>{kerf::v1::JobState::RUNNING,
                                                                   kerf::v1::JobState::QUEUED}));
  EXPECT_EQ(c.list.labels.at("a"), "b");
  EXPECT_EQ(c.list.limit, 5);
  EXPECT_EQ(c.format, OutputFormat::kJson);
  EXPECT_NE(error_of({"list", "--state", "done"}).find("not a job state"), std::string::npos);
  EXPECT_NE(error_of({"list", "--state", "UNKNOWN"}).find("not a job state"), std::string::npos);
  EXPECT_NE(error_of({"list", "--limit", "-1"}).find("out of range"), std::string::npos);
  EXPECT_NE(error_of({"list", "extra"}).find("unexpected argument 'extra'"), std::string::npos);
}

TEST(Options, QueryFilters) {
  const Command c = parse({"query", "--range", "wire.speed_m_per_s=5:", "--range=rz_m=:1e-6",
                           "--grit", "F500", "--grit", "F600", "--model-version", "*",
                           "--limit", "20", "--csv"});
  ASSERT_EQ(c.verb, Verb::kQuery);
  ASSERT_EQ(c.query.ranges.size(), 2u);
  EXPECT_EQ(c.query.ranges[0].field, "wire.speed_m_per_s");
  EXPECT_EQ(c.query.ranges[0].min, 5.0);
  EXPECT_FALSE(c.query.ranges[0].max);
  EXPECT_EQ(c.query.ranges[1].max, 1e-6);
  EXPECT_EQ(c.query.grits, (std::vector<std::string>{"F500", "F600"}));
  EXPECT_EQ(c.query.model_version, "*");
  EXPECT_EQ(c.query.limit, 20);
  EXPECT_EQ(c.format, OutputFormat::kCsv);
  EXPECT_EQ(parse({"query"}).query.model_version, "");
  EXPECT_NE(error_of({"query", "--json", "--csv"}).find("exclude each other"), std::string::npos);
  EXPECT_NE(error_of({"query", "--range", "x"}).find("FIELD=MIN:MAX"), std::string::npos);
  EXPECT_NE(error_of({"query", "--grit="}).find("--grit needs"), std::string::npos);
}

}  // namespace
}  // namespace kerf::client
