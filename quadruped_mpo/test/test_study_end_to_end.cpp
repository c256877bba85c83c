// The in-process study end to end, through its executables: run_study.py's small preset runs the
// whole grid (train_move per run, MuJoCo, tiny networks), writes CSVs of the expected shape, the
// figures and the summary; an interrupted run resumes from its checkpoint to the same curve while
// the finished runs are left untouched; plot_study.py draws a single run's curve; gait_symmetry
// measures a run from its checkpoint or, where only that is kept, its exported policy file.
// Paths of the programs come from the build (compile definitions).
#include <gtest/gtest.h>

#include <algorithm>

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "quadruped_common/atomic_file.h"
#include "quadruped_mpo/agent/training_statistics.h"
#include "study_test_helpers.h"

namespace {

using namespace quadruped_mpo_study_test;

const std::string kTrainMove = QUADRUPED_MPO_TRAIN_MOVE;
const std::string kGaitSymmetry = QUADRUPED_MPO_GAIT_SYMMETRY;
const std::string kExportPolicy = QUADRUPED_MPO_EXPORT_POLICY;
const std::string kRunStudy = QUADRUPED_MPO_SCRIPTS "/run_study.py";
const std::string kPlotStudy = QUADRUPED_MPO_SCRIPTS "/plot_study.py";
const std::string kGaitStudy = QUADRUPED_MPO_SCRIPTS "/gait_study.py";
const std::string kPairedStudy = QUADRUPED_MPO_SCRIPTS "/paired_study.py";
const std::string kRightingAnalysis = QUADRUPED_MPO_SCRIPTS "/righting_analysis.py";
const std::string kPython = QUADRUPED_MPO_PYTHON;

std::int64_t sizeOf(const std::string& path) {
  struct stat info;
  return ::stat(path.c_str(), &info) == 0 ? static_cast<std::int64_t>(info.st_size) : -1;
}

// Modification time in nanoseconds.
std::int64_t mtimeOf(const std::string& path) {
  struct stat info;
  if (::stat(path.c_str(), &info) != 0) return -1;
  return static_cast<std::int64_t>(info.st_mtim.tv_sec) * 1000000000 + info.st_mtim.tv_nsec;
}

// A CSV line without its gradient_steps_per_second field (wall-clock, not reproducible).
std::string withoutRate(const std::string& line) {
  const std::vector<std::string>& columns = quadruped_mpo::statisticsColumns();
  const auto rate = std::find(columns.begin(), columns.end(), "gradient_steps_per_second") - columns.begin();
  std::istringstream fields(line);
  std::string kept, field;
  for (long i = 0; std::getline(fields, field, ','); ++i) {
    if (i != rate) kept += (kept.empty() ? "" : ",") + field;
  }
  return kept;
}

std::string header() {
  std::string h;
  for (const std::string& c : quadruped_mpo::statisticsColumns()) h += (h.empty() ? "" : ",") + c;
  return h;
}

class StudyEndToEnd : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/quadruped_study_XXXXXX";
    ASSERT_NE(::mkdtemp(pattern), nullptr);
    dir_ = pattern;
  }
  void TearDown() override {
    if (!HasFailure()) std::system(("rm -rf " + shellQuote(dir_)).c_str());
    else std::printf("kept %s for inspection\n", dir_.c_str());
  }
  std::string studyCommand(const std::string& output) const {
    return kPython + " " + shellQuote(kRunStudy) + " --preset small --jobs 2 --output-dir " + shellQuote(output) +
           " --train-move " + shellQuote(kTrainMove) + " --plot-study " + shellQuote(kPlotStudy);
  }
  std::string dir_;
};

const char* kTasks[] = {"walk", "run"};
const char* kConditions[] = {"normal", "augmented"};
const int kBatches[] = {256, 512};
const int kSeeds[] = {0, 1};

std::vector<std::string> runNames() {
  std::vector<std::string> names;
  for (const char* t : kTasks)
    for (int b : kBatches)
      for (const char* c : kConditions)
        for (int s : kSeeds) names.push_back(std::string(t) + "_" + c + "_b" + std::to_string(b) + "_s" + std::to_string(s));
  return names;
}

TEST_F(StudyEndToEnd, TheSmallGridRunsPlotsAndResumesWithoutRedoingFinishedRuns) {
  const std::string study = dir_ + "/study";
  ASSERT_EQ(run(studyCommand(study), dir_ + "/first.log"), 0) << quadruped_common::readWholeFile(dir_ + "/first.log");

  // Every run: its files, the CSV's header and one row per episode. The small preset: 600 env
  // steps of 50-step episodes = 12 training episodes, an evaluation after every 3 = 4 more rows.
  const std::vector<std::string> names = runNames();
  ASSERT_EQ(names.size(), 16u);
  for (const std::string& name : names) {
    const std::string run_dir = study + "/" + name;
    for (const char* file : {"learning_curve.csv", "checkpoint.bin", "settings.yaml", "done", "train.log"}) {
      EXPECT_TRUE(exists(run_dir + "/" + file)) << run_dir << "/" << file;
    }
    const std::vector<std::string> rows = lines(quadruped_common::readWholeFile(run_dir + "/learning_curve.csv"));
    ASSERT_EQ(rows.size(), 17u) << name;
    EXPECT_EQ(rows[0], header());
    int evaluations = 0;
    for (size_t i = 1; i < rows.size(); ++i) {
      const auto columns = quadruped_mpo::statisticsColumns().size();
      EXPECT_EQ(static_cast<std::size_t>(std::count(rows[i].begin(), rows[i].end(), ',')), columns - 1)
          << name << " row " << i;
      // episode column = row number; evaluation rows have no episode return.
      std::istringstream fields(rows[i]);
      std::vector<std::string> f;
      for (std::string v; std::getline(fields, v, ',');) f.push_back(v);
      ASSERT_EQ(f.size(), columns);
      EXPECT_EQ(std::stoi(f[2]), static_cast<int>(i)) << name;
      if (f[3] == "nan") {
        ++evaluations;
        EXPECT_NE(f[4], "nan") << name << " row " << i;
      }
    }
    EXPECT_EQ(evaluations, 4) << name;
    // The last row: every training step counted, learning happened.
    EXPECT_NE(rows.back().find(",600,16,"), std::string::npos) << rows.back();
  }
  for (const char* file : {"returns.png", "mirror_error.png", "righting.png", "summary.md"}) {
    EXPECT_GT(sizeOf(study + "/" + file), 1000) << file;
  }
  EXPECT_NE(quadruped_common::readWholeFile(study + "/study.json").find("walk_normal_b256_s0"), std::string::npos);
  const std::string summary = quadruped_common::readWholeFile(study + "/summary.md");
  EXPECT_NE(summary.find("## walk, batch 256"), std::string::npos);
  EXPECT_NE(summary.find("## run, batch 512"), std::string::npos);
  EXPECT_NE(summary.find("augmented / normal"), std::string::npos);

  // Interrupt one run: its state as a kill after episode 10 of 16 leaves it. The checkpoint is
  // the one of episode 8 (a train_move run of the same arguments with half the budget), the CSV
  // holds two rows more than the checkpoint, and there is no done marker.
  const std::string victim = study + "/walk_augmented_b256_s1";
  const std::string reference = quadruped_common::readWholeFile(victim + "/learning_curve.csv");
  const std::vector<std::string> log = lines(quadruped_common::readWholeFile(victim + "/train.log"));
  ASSERT_FALSE(log.empty());
  ASSERT_EQ(log[0].rfind("$ ", 0), 0u);
  std::string command = log[0].substr(2);
  const std::string budget = "--env-steps 600";
  ASSERT_NE(command.find(budget), std::string::npos) << command;
  command.replace(command.find(budget), budget.size(), "--env-steps 300");
  const std::string partial = dir_ + "/partial";
  command.replace(command.find("--output-dir " + victim), std::string("--output-dir " + victim).size(),
                  "--output-dir " + partial);
  ASSERT_EQ(run(command + " --quiet", dir_ + "/partial.log"), 0) << quadruped_common::readWholeFile(dir_ + "/partial.log");
  const std::vector<std::string> ref_rows = lines(reference);
  std::string interrupted;
  for (size_t i = 0; i <= 10; ++i) interrupted += ref_rows[i] + "\n";
  quadruped_common::writeFileAtomically(victim + "/learning_curve.csv", interrupted + "0,55");  // and a torn row
  ASSERT_EQ(std::rename((partial + "/checkpoint.bin").c_str(), (victim + "/checkpoint.bin").c_str()), 0);
  ASSERT_EQ(std::remove((victim + "/done").c_str()), 0);

  // The other runs' files, to be left as they are.
  std::map<std::string, std::pair<std::int64_t, std::string>> before;
  for (const std::string& name : names) {
    if (study + "/" + name == victim) continue;
    for (const char* file : {"learning_curve.csv", "checkpoint.bin", "settings.yaml", "done"}) {
      const std::string path = study + "/" + name + "/" + file;
      before[path] = {mtimeOf(path), quadruped_common::readWholeFile(path)};
    }
  }

  // Again: 15 runs skipped, the victim resumed to the same curve.
  ASSERT_EQ(run(studyCommand(study), dir_ + "/second.log"), 0) << quadruped_common::readWholeFile(dir_ + "/second.log");
  const std::string second = quadruped_common::readWholeFile(dir_ + "/second.log");
  size_t skipped = 0;
  for (size_t at = second.find("skipped (done)"); at != std::string::npos; at = second.find("skipped (done)", at + 1)) {
    ++skipped;
  }
  EXPECT_EQ(skipped, 15u) << second;
  for (const auto& [path, state] : before) {
    EXPECT_EQ(mtimeOf(path), state.first) << path << " was rewritten";
    EXPECT_EQ(quadruped_common::readWholeFile(path), state.second) << path << " changed";
  }
  EXPECT_TRUE(exists(victim + "/done"));
  const std::vector<std::string> resumed = lines(quadruped_common::readWholeFile(victim + "/learning_curve.csv"));
  ASSERT_EQ(resumed.size(), ref_rows.size());
  for (size_t i = 0; i < resumed.size(); ++i) {
    EXPECT_EQ(withoutRate(resumed[i]), withoutRate(ref_rows[i])) << "row " << i;
  }
  EXPECT_NE(quadruped_common::readWholeFile(victim + "/train.log").find("resumed at episode 8"), std::string::npos);

  // A single run's curve.
  ASSERT_EQ(run(kPython + " " + shellQuote(kPlotStudy) + " " + shellQuote(victim), dir_ + "/single.log"), 0)
      << quadruped_common::readWholeFile(dir_ + "/single.log");
  EXPECT_GT(sizeOf(victim + "/learning_curve.png"), 1000);

  // The gait of its final policy: the checkpoint loads with the run's settings.yaml.
  ASSERT_EQ(run(shellQuote(kGaitSymmetry) + " --episodes 1 --run-dir " + shellQuote(victim), dir_ + "/gait.log"), 0)
      << quadruped_common::readWholeFile(dir_ + "/gait.log");
  const std::string gait = quadruped_common::readWholeFile(dir_ + "/gait.log");
  for (const char* key : {"policy_mirror_error: ", "torque_symmetry_index_instantaneous: ",
                          "torque_symmetry_index_robinson: "}) {
    const size_t at = gait.find(key);
    ASSERT_NE(at, std::string::npos) << gait;
    const double value = std::atof(gait.c_str() + at + std::strlen(key));
    EXPECT_GT(value, 0.0) << key;  // an untrained policy is not exactly symmetric
    EXPECT_LE(value, 2.0) << key;
  }
  EXPECT_NE(gait.find("pairs: 8"), std::string::npos) << gait;

  // The same gait from the run's exported policy file and settings alone (what a committed study
  // run keeps): the same episode length from settings.yaml and the same figures.
  const std::string kept = dir_ + "/policy_only";
  ASSERT_EQ(::mkdir(kept.c_str(), 0755), 0);
  std::ofstream(kept + "/settings.yaml") << quadruped_common::readWholeFile(victim + "/settings.yaml");
  ASSERT_EQ(run(shellQuote(kExportPolicy) + " --checkpoint " + shellQuote(victim + "/checkpoint.bin") + " --output " +
                    shellQuote(kept + "/policy.bin"),
                dir_ + "/export.log"),
            0)
      << quadruped_common::readWholeFile(dir_ + "/export.log");
  ASSERT_EQ(run(shellQuote(kGaitSymmetry) + " --episodes 1 --run-dir " + shellQuote(kept), dir_ + "/gait_kept.log"), 0)
      << quadruped_common::readWholeFile(dir_ + "/gait_kept.log");
  const std::string gait_kept = quadruped_common::readWholeFile(dir_ + "/gait_kept.log");
  EXPECT_NE(gait_kept.find("from policy.bin"), std::string::npos) << gait_kept;
  EXPECT_EQ(gait_kept.substr(gait_kept.find("episodes: ")), gait.substr(gait.find("episodes: ")));
  EXPECT_NE(gait_kept.find("batch 256"), std::string::npos) << gait_kept;

  // A directory with neither a checkpoint nor a policy file is refused, naming both.
  const std::string bare = dir_ + "/bare_run";
  ASSERT_EQ(::mkdir(bare.c_str(), 0755), 0);
  EXPECT_EQ(run(shellQuote(kGaitSymmetry) + " --run-dir " + shellQuote(bare), dir_ + "/gait_bare.log"), 1);
  EXPECT_NE(quadruped_common::readWholeFile(dir_ + "/gait_bare.log").find("neither checkpoint.bin nor policy.bin"),
            std::string::npos)
      << quadruped_common::readWholeFile(dir_ + "/gait_bare.log");

  // The gait of every final policy of the grid, one table row per task, batch and condition.
  ASSERT_EQ(run(kPython + " " + shellQuote(kGaitStudy) + " " + shellQuote(study) + " --episodes 1 --gait-symmetry " +
                    shellQuote(kGaitSymmetry),
                dir_ + "/gait_study.log"),
            0)
      << quadruped_common::readWholeFile(dir_ + "/gait_study.log");
  std::istringstream table(quadruped_common::readWholeFile(study + "/gait_symmetry.md"));
  int rows = 0;
  for (std::string line; std::getline(table, line);) {
    if (line.rfind("| walk |", 0) == 0 || line.rfind("| run |", 0) == 0) {
      ++rows;
      EXPECT_NE(line.find("| 2 |"), std::string::npos) << "two seeds per cell: " << line;
    }
  }
  EXPECT_EQ(rows, 8);

  EXPECT_NE(quadruped_common::readWholeFile(study + "/gait_symmetry.md").find(": 1 evaluation episodes"),
            std::string::npos);

  // Again at 2 episodes: the kept 1-episode outputs are measured again from the checkpoints, and a
  // finished run with no policy kept is named as not measured.
  const std::string lost = study + "/walk_normal_b256_s9";
  ASSERT_EQ(::mkdir(lost.c_str(), 0755), 0);
  std::ofstream(lost + "/done") << "done\n";
  ASSERT_EQ(run(kPython + " " + shellQuote(kGaitStudy) + " " + shellQuote(study) + " --episodes 2 --gait-symmetry " +
                    shellQuote(kGaitSymmetry),
                dir_ + "/gait_study_lost.log"),
            0)
      << quadruped_common::readWholeFile(dir_ + "/gait_study_lost.log");
  const std::string with_lost = quadruped_common::readWholeFile(study + "/gait_symmetry.md");
  EXPECT_NE(with_lost.find("Not measured"), std::string::npos) << with_lost;
  EXPECT_NE(with_lost.find("walk_normal_b256_s9"), std::string::npos) << with_lost;
  EXPECT_NE(with_lost.find("| walk | 256 | normal | 2 |"), std::string::npos) << with_lost;
  EXPECT_NE(with_lost.find(": 2 evaluation episodes"), std::string::npos) << with_lost;
  EXPECT_NE(quadruped_common::readWholeFile(victim + "/gait_symmetry.txt").find("episodes: 2 x"), std::string::npos);
}

// paired_study.py on curves whose answer is known: normal returns 100 for every seed, augmented
// 100 + 10 s for seeds 1, 2, 3, so the paired AUC differences are 10, 20, 30: mean 20, sd 10, and
// a smallest detectable difference of (t_0.975 + t_0.8 at 2 degrees of freedom) * 10 / sqrt 3 = 31.0.
TEST_F(StudyEndToEnd, PairedStudyGivesTheKnownDifferenceItsIntervalAndTheDetectableEffect) {
  const std::string study = dir_ + "/paired";
  ASSERT_EQ(::mkdir(study.c_str(), 0755), 0);
  const std::vector<std::string>& columns = quadruped_mpo::statisticsColumns();
  auto column = [&](const char* name) {
    return static_cast<size_t>(std::find(columns.begin(), columns.end(), name) - columns.begin());
  };
  for (const char* condition : {"normal", "augmented"}) {
    for (int seed = 1; seed <= 3; ++seed) {
      const std::string run_dir = study + "/walk_" + condition + "_b256_s" + std::to_string(seed);
      ASSERT_EQ(::mkdir(run_dir.c_str(), 0755), 0);
      std::ofstream(run_dir + "/settings.yaml") << "batch_size: 256\nseed: " << seed << "\ncondition: " << condition
                                                << "\nrun:\n  task: walk\n";
      const double value = std::string(condition) == "normal" ? 100.0 : 100.0 + 10.0 * seed;
      std::ofstream csv(run_dir + "/learning_curve.csv");
      csv << header() << "\n";
      // One evaluation row at each of gradient steps 0, 100, 200 (righting rate 0.5, upright 900).
      for (int step = 0; step <= 200; step += 100) {
        std::vector<std::string> row(columns.size(), "");
        row[column("gradient_step")] = std::to_string(step);
        row[column("evaluation_return")] = std::to_string(value);
        row[column("righting_rate")] = "0.5";
        row[column("upright_return")] = "900";
        std::string line;
        for (size_t i = 0; i < row.size(); ++i) line += (i ? "," : "") + row[i];
        csv << line << "\n";
      }
    }
  }
  ASSERT_EQ(run(kPython + " " + shellQuote(kPairedStudy) + " " + shellQuote(study), dir_ + "/paired.log"), 0)
      << quadruped_common::readWholeFile(dir_ + "/paired.log");
  const std::string text = quadruped_common::readWholeFile(study + "/comparison.md");
  EXPECT_NE(text.find("3 paired seeds: normal 100.0, augmented 120.0; **augmented - normal = 20.0 ["), std::string::npos)
      << text;
  EXPECT_NE(text.find("sd of the paired differences 10.0"), std::string::npos) << text;
  EXPECT_NE(text.find("80% power): 31.0."), std::string::npos) << text;
  // The interval of a mean over three seeds lies within their range.
  const size_t at = text.find("= 20.0 [");
  ASSERT_NE(at, std::string::npos);
  const double low = std::atof(text.c_str() + at + 8);
  EXPECT_GE(low, 10.0);
  EXPECT_LT(low, 20.0);
  EXPECT_NE(text.find("| normal | righting rate | 0.50 [0.50, 0.50]"), std::string::npos) << text;
  EXPECT_NE(text.find("| augmented | return | 120.0 [110.0, 130.0]"), std::string::npos) << text;
  // A directory without runs is refused.
  const std::string empty = dir_ + "/empty";
  ASSERT_EQ(::mkdir(empty.c_str(), 0755), 0);
  EXPECT_EQ(run(kPython + " " + shellQuote(kPairedStudy) + " " + shellQuote(empty), dir_ + "/empty.log"), 1);
  EXPECT_NE(quadruped_common::readWholeFile(dir_ + "/empty.log").find("no runs"), std::string::npos);
}

// gait_study.py's paired rows on kept gait outputs whose answer is known: normal mirror error 1.0
// for seeds 1-3, augmented 1 - 0.1 s, so the differences are -0.1, -0.2, -0.3 (mean -0.200, sd
// 0.100, detectable (t_0.975 + t_0.8 at 2 degrees of freedom) * 0.1 / sqrt 3 = 0.310), lower on
// all three seeds (sign test p = 0.25); the instantaneous index higher on all three, Robinson's
// tied on all three (p = 1). Seed 4 has only a normal run and stays out of the pairs.
TEST_F(StudyEndToEnd, GaitStudyPairsTheGaitMeasuresBySeedWithTheKnownDifference) {
  const std::string study = dir_ + "/gait_pairs";
  ASSERT_EQ(::mkdir(study.c_str(), 0755), 0);
  for (const char* condition : {"normal", "augmented"}) {
    for (int seed = 1; seed <= 4; ++seed) {
      const bool normal = std::string(condition) == "normal";
      if (!normal && seed == 4) continue;
      const std::string run_dir = study + "/walk_" + condition + "_b256_s" + std::to_string(seed);
      ASSERT_EQ(::mkdir(run_dir.c_str(), 0755), 0);
      std::ofstream(run_dir + "/done") << "done\n";
      // A kept output and no policy: gait_study reads it as it is (the tool is never run).
      std::ofstream(run_dir + "/gait_symmetry.txt")
          << "run: " << run_dir << "\nepisodes: 1 x 1000 steps, returns: 500.0\n"
          << "policy_mirror_error: " << (seed == 4 ? 100.0 : normal ? 1.0 : 1.0 - 0.1 * seed) << "\n"
          << "torque_symmetry_index_instantaneous: " << (normal ? 1.0 : 1.0 + 0.1 * seed) << "\n"
          << "torque_symmetry_index_robinson: 0.5\n";
    }
  }
  ASSERT_EQ(run(kPython + " " + shellQuote(kGaitStudy) + " " + shellQuote(study) + " --episodes 1 --gait-symmetry /bin/false",
                dir_ + "/gait_pairs.log"),
            0)
      << quadruped_common::readWholeFile(dir_ + "/gait_pairs.log");
  const std::string text = quadruped_common::readWholeFile(study + "/gait_symmetry.md");
  EXPECT_NE(text.find("## walk, batch 256: augmented - normal, paired by seed (3 seeds: 1, 2, 3)"), std::string::npos)
      << text;
  EXPECT_NE(text.find("| mirror error | 1.000 | 0.800 | -0.200 ["), std::string::npos) << text;
  EXPECT_NE(text.find("] | 0.100 | 0.310 | 3 of 3 (0.250) |"), std::string::npos) << text;
  EXPECT_NE(text.find("| SI inst. | 1.000 | 1.200 | 0.200 ["), std::string::npos) << text;
  EXPECT_NE(text.find("| 0 of 3 (0.250) |"), std::string::npos) << text;
  EXPECT_NE(text.find("| SI Robinson | 0.500 | 0.500 | 0.000 [0.000, 0.000] | 0.000 | 0.000 | 0 of 3 (1.000) |"),
            std::string::npos)
      << text;
  // The per-condition table still counts every seed: four normal, three augmented.
  EXPECT_NE(text.find("| walk | 256 | normal | 4 |"), std::string::npos) << text;
  EXPECT_NE(text.find("| walk | 256 | augmented | 3 |"), std::string::npos) << text;
}

// righting_analysis.py on a curve whose answer is known: 20 training episodes of 1000 steps, the
// odd ones upright starts, the even ones back starts that end on the back (episodes 2-6), on the
// side (8-12) and upright (14-20, the first at 14,000 env steps); temperature 0.1 in the first
// 10,000 steps and 0.3 after. Windows of 10,000 steps.
TEST_F(StudyEndToEnd, RightingAnalysisCountsWhereBackStartsEnd) {
  const std::string run_dir = dir_ + "/righting_run";
  ASSERT_EQ(::mkdir(run_dir.c_str(), 0755), 0);
  const std::vector<std::string>& columns = quadruped_mpo::statisticsColumns();
  auto column = [&](const char* name) {
    return static_cast<size_t>(std::find(columns.begin(), columns.end(), name) - columns.begin());
  };
  std::ofstream csv(run_dir + "/learning_curve.csv");
  csv << header() << "\n";
  for (int episode = 1; episode <= 20; ++episode) {
    std::vector<std::string> row(columns.size(), "nan");
    row[column("gradient_step")] = std::to_string(episode * 100);
    row[column("environment_steps")] = std::to_string(episode * 1000);
    row[column("episode")] = std::to_string(episode);
    row[column("episode_return")] = "100";
    row[column("temperature")] = episode <= 10 ? "0.1" : "0.3";
    const bool back = episode % 2 == 0;
    row[column("start_upright")] = back ? "-0.9" : "0.9";
    row[column("end_upright")] = !back ? "0.9" : episode <= 6 ? "-0.9" : episode <= 12 ? "0.1" : "0.8";
    std::string line;
    for (size_t i = 0; i < row.size(); ++i) line += (i ? "," : "") + row[i];
    csv << line << "\n";
  }
  csv.close();
  const std::string out = dir_ + "/righting_out";
  ASSERT_EQ(run(kPython + " " + shellQuote(kRightingAnalysis) + " --output " + shellQuote(out) + " --window 10000 r=" +
                    shellQuote(run_dir),
                dir_ + "/righting.log"),
            0)
      << quadruped_common::readWholeFile(dir_ + "/righting.log");
  const std::string text = quadruped_common::readWholeFile(out + "/righting_analysis.md");
  EXPECT_NE(text.find("| r | 14000 | never | 4 of 10 | 3 of 10 |"), std::string::npos) << text;
  // Window 0-10k: back starts 2, 4, 6 (back), 8, 10 (side); 10k-20k: 12 (side), 14-20 (upright).
  EXPECT_NE(text.find("| r | 0k-10k | 5 | 0.60 / 0.40 / 0.00 | 100 | 0.100 |"), std::string::npos) << text;
  EXPECT_NE(text.find("| r | 10k-20k | 5 | 0.00 / 0.20 / 0.80 | 100 | 0.300 |"), std::string::npos) << text;
  EXPECT_TRUE(exists(out + "/righting_analysis.png"));
  // A run directory without a curve is refused naming it.
  EXPECT_EQ(run(kPython + " " + shellQuote(kRightingAnalysis) + " --output " + shellQuote(out) + " r=" +
                    shellQuote(dir_ + "/nothing"),
                dir_ + "/righting_bad.log"),
            2);
  EXPECT_NE(quadruped_common::readWholeFile(dir_ + "/righting_bad.log").find("nothing"), std::string::npos);
}

// paired_study.py's env-step measures on curves whose answer is known (blocks at 100k-400k env
// steps). Righting rate >= 0.5 first at 200k, 300k and never (censored at 400k) for normal, at 100k,
// 100k and 300k for augmented: differences -100k, -200k, -100k (mean -133,333, sd 57,735, detectable
// (4.303 + 1.061) * 57,735 / sqrt 3 = 178,800). Return 500 (normal, never 600) and 700 (augmented).
TEST_F(StudyEndToEnd, PairedStudyTimesToRightingAndReturnWithCensoredSeeds) {
  const std::string study = dir_ + "/events";
  ASSERT_EQ(::mkdir(study.c_str(), 0755), 0);
  const std::vector<std::string>& columns = quadruped_mpo::statisticsColumns();
  auto column = [&](const char* name) {
    return static_cast<size_t>(std::find(columns.begin(), columns.end(), name) - columns.begin());
  };
  const double righting[2][3][4] = {{{0, 0.6, 0.7, 0.8}, {0, 0, 0.5, 0.6}, {0, 0.1, 0.2, 0.3}},
                                    {{0.5, 0.6, 0.7, 0.8}, {0.9, 0.9, 0.9, 0.9}, {0, 0, 0.6, 0.7}}};
  for (int arm = 0; arm < 2; ++arm) {
    const std::string condition = arm == 0 ? "normal" : "augmented";
    for (int seed = 1; seed <= 3; ++seed) {
      const std::string run_dir = study + "/walk_" + condition + "_b256_s" + std::to_string(seed);
      ASSERT_EQ(::mkdir(run_dir.c_str(), 0755), 0);
      // Run directories as the older runs kept them (config.txt, no settings.yaml).
      std::ofstream(run_dir + "/config.txt") << "task=walk\nmpo.batch_size=256\ncondition=" << condition
                                             << "\nmpo.seed=" << seed << "\n";
      std::ofstream csv(run_dir + "/learning_curve.csv");
      csv << header() << "\n";
      for (int block = 0; block < 4; ++block) {
        std::vector<std::string> row(columns.size(), "nan");
        row[column("gradient_step")] = std::to_string((block + 1) * 50000);
        row[column("environment_steps")] = std::to_string((block + 1) * 100000);
        const std::string value = arm == 0 ? "500" : "700";
        row[column("evaluation_return")] = value;
        row[column("evaluation_mean_return")] = value;
        row[column("righting_rate")] = std::to_string(righting[arm][seed - 1][block]);
        row[column("upright_return")] = "900";
        std::string line;
        for (size_t i = 0; i < row.size(); ++i) line += (i ? "," : "") + row[i];
        csv << line << "\n";
      }
    }
  }
  ASSERT_EQ(run(kPython + " " + shellQuote(kPairedStudy) + " " + shellQuote(study), dir_ + "/events.log"), 0)
      << quadruped_common::readWholeFile(dir_ + "/events.log");
  const std::string text = quadruped_common::readWholeFile(study + "/comparison.md");
  EXPECT_NE(text.find("| env steps to righting rate >= 0.5 | 300000 | 166667 | -133333 ["), std::string::npos) << text;
  EXPECT_NE(text.find("| 57735 | 178800 | 1 / 0 |"), std::string::npos) << text;
  EXPECT_NE(text.find("| env steps to return >= 600 | 400000 | 100000 | -300000 [-300000, -300000] | 0 | 0 | 3 / 0 |"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("| final return (last 3 blocks) | 500.0 | 700.0 | 200.0 [200.0, 200.0] |"), std::string::npos)
      << text;
  EXPECT_NE(text.find("| righting rate at 100k | 0.00 | 0.47 | 0.47 ["), std::string::npos) << text;
  EXPECT_NE(text.find("| righting rate at 400k | 0.57 | 0.80 |"), std::string::npos) << text;
}

TEST_F(StudyEndToEnd, TrainMoveRefusesBadArgumentsNamingThem) {
  const std::string log = dir_ + "/bad.log";
  EXPECT_EQ(run(shellQuote(kTrainMove) + " --output-dir " + shellQuote(dir_ + "/x") + " --env-steps 10 --task swim", log), 2);
  EXPECT_NE(quadruped_common::readWholeFile(log).find("swim"), std::string::npos);
  EXPECT_EQ(run(shellQuote(kTrainMove) + " --output-dir " + shellQuote(dir_ + "/x"), log), 2);  // no budget
  EXPECT_NE(quadruped_common::readWholeFile(log).find("budget"), std::string::npos);
  EXPECT_EQ(run(shellQuote(kTrainMove) + " --output-dir " + shellQuote(dir_ + "/x") + " --env-steps 10 --batch-size 0", log), 2);
  EXPECT_NE(quadruped_common::readWholeFile(log).find("batch_size"), std::string::npos);
  EXPECT_FALSE(exists(dir_ + "/x"));
  // A directory that holds a run is refused unless resumed or overwritten on purpose.
  const std::string again = shellQuote(kTrainMove) + " --output-dir " + shellQuote(dir_ + "/y") +
                            " --env-steps 20 --episode-steps 10 --quiet --policy-layers 8 --critic-layers 8";
  ASSERT_EQ(run(again, log), 0);
  const std::string curve = quadruped_common::readWholeFile(dir_ + "/y/learning_curve.csv");
  EXPECT_EQ(run(again, log), 2);
  EXPECT_NE(quadruped_common::readWholeFile(log).find("already holds a run (checkpoint.bin, learning_curve.csv, done)"),
            std::string::npos)
      << quadruped_common::readWholeFile(log);
  EXPECT_NE(quadruped_common::readWholeFile(log).find("--overwrite"), std::string::npos);
  EXPECT_EQ(quadruped_common::readWholeFile(dir_ + "/y/learning_curve.csv"), curve) << "the refused run changed the curve";
  EXPECT_EQ(run(again + " --resume", log), 0);  // done already: nothing to run
  EXPECT_EQ(run(again + " --overwrite", log), 0);
  EXPECT_TRUE(exists(dir_ + "/y/done"));
  // gait_symmetry parses its numbers whole: "ten" and "3x" are refused naming the flag.
  for (const char* episodes : {"ten", "3x"}) {
    EXPECT_EQ(run(shellQuote(kGaitSymmetry) + " --run-dir " + shellQuote(dir_) + " --episodes " + episodes, log), 2);
    EXPECT_NE(quadruped_common::readWholeFile(log).find("--episodes"), std::string::npos)
        << quadruped_common::readWholeFile(log);
  }
}

// The pids the fake train_moves wrote, a line each, into dir/list.
std::vector<pid_t> pidsIn(const std::string& dir) {
  std::vector<pid_t> pids;
  std::istringstream names(readFile(dir + "/list"));
  for (std::string name; std::getline(names, name);) {
    if (!name.empty()) pids.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return pids;
}

// Whether pid is a live process (a zombie counts as ended).
bool alive(pid_t pid) {
  if (::kill(pid, 0) != 0) return errno != ESRCH;
  const std::string stat = readFile("/proc/" + std::to_string(pid) + "/stat");
  if (stat.empty()) return false;
  const auto close = stat.rfind(')');
  return close == std::string::npos || close + 2 >= stat.size() || stat[close + 2] != 'Z';
}

TEST_F(StudyEndToEnd, ASignalThatStopsRunStudyStopsTheRunsItStarted) {
  // A stand-in for train_move that says its pid and sleeps: what is tested is run_study's handling
  // of its children, not training.
  const std::string pids = dir_ + "/pids";
  ASSERT_EQ(::mkdir(pids.c_str(), 0755), 0);
  const std::string fake = dir_ + "/fake_train_move";
  {
    std::ofstream out(fake);
    out << "#!/bin/sh\necho $$ >> " << shellQuote(pids + "/list") << "\nexec sleep 300\n";
  }
  ASSERT_EQ(::chmod(fake.c_str(), 0755), 0);
  for (int signum : {SIGTERM, SIGHUP}) {
    ::unlink((pids + "/list").c_str());
    const std::string log = dir_ + "/study_" + std::to_string(signum) + ".log";
    // run_study on two runs at once (walk, batch 256, both conditions, seed 0), in the background.
    const pid_t study = ::fork();
    ASSERT_GE(study, 0);
    if (study == 0) {
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      const std::string output = dir_ + "/study_" + std::to_string(signum);
      ::execl(kPython.c_str(), kPython.c_str(), kRunStudy.c_str(), "--preset", "small", "--jobs", "2", "--tasks", "walk",
              "--batches", "256", "--seeds", "0", "--no-plot", "--output-dir", output.c_str(), "--train-move",
              fake.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    // Both runs started (30 s at most), then the signal.
    for (int i = 0; i < 300 && pidsIn(pids).size() < 2; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const std::vector<pid_t> runs = pidsIn(pids);
    ASSERT_EQ(runs.size(), 2u) << quadruped_common::readWholeFile(log);
    for (pid_t pid : runs) EXPECT_TRUE(alive(pid)) << pid;
    ASSERT_EQ(::kill(study, signum), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(study, &status, 0), study);
    // Neither run is left behind (any that is, is killed here), and run_study exits 128 + the
    // signal, saying so.
    for (pid_t pid : runs) {
      EXPECT_FALSE(alive(pid)) << "train_move " << pid << " outlived run_study (signal " << signum << ")";
      if (alive(pid)) ::kill(pid, SIGKILL);
    }
    ASSERT_TRUE(WIFEXITED(status)) << "run_study died of the signal: " << quadruped_common::readWholeFile(log);
    EXPECT_EQ(WEXITSTATUS(status), 128 + signum);
    EXPECT_NE(quadruped_common::readWholeFile(log).find("stopped by signal " + std::to_string(signum) +
                                                         "; 2 running train_move processes stopped"),
              std::string::npos)
        << quadruped_common::readWholeFile(log);
  }
}

}  // namespace
