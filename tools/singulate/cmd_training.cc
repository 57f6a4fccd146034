// Likelihood-model training (issue 7, paper Sec. V-D, V-E):
//   `singulate train-sequences`  generates labelled push sequences on single- and
//                                multi-item piles (sim/training/training_sequences.h)
//   `singulate fit-likelihood`   fits the histogram model from a training set
//   `singulate roc`              ROC curves of the accumulated-ratio classifier (Fig. 7)
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/paths.h"
#include "decision/episode_config.h"
#include "frame/frame_io.h"
#include "perception/likelihood_model.h"
#include "perception/roc.h"
#include "perception/training_data.h"
#include "sim/episode/episode_runner.h"
#include "sim/training/training_sequences.h"
#include "tools/singulate/commands.h"
#include "tools/singulate/python_figures.h"
#include "tools/singulate/scenario_loading.h"

namespace singulate::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;
using perception::PileLabel;

struct SequencesOptions {
  int sequences = 200;
  int start_index = 0;
  std::uint64_t seed = 1;
  std::string out;
  std::string scenario;
  std::string config;
  sim::TrainingSequenceConfig training;
  bool force = false;
};

struct FitOptions {
  std::string dir;
  std::string out;
  // 10. More bins fit held-out training seeds better (24: +0.2 nats per push, a higher AUC), but
  // the test piles' scores sit lower than the training piles' (single items in clutter: median
  // 0.94 against 0.98), and 24 bins put them among the training multiples: adaptive paper_b took
  // 18.8 pushes per counted item against 12.3 (BENCHMARKS.md, "The model's bins").
  int bins = 10;
  // The paper's dense score. The single-motion score separates held-out training pushes better
  // after one or two pushes, but single items in a cluttered pile leave more unexplained than
  // the training piles' items, so their ratios fall under 1 and the adaptive loop keeps pushing.
  std::string feature = "dense_score";
  bool force = false;
};

struct RocOptions {
  std::string dir;
  std::string model;
  std::string out;
  int max_pushes = 5;
  double threshold = 6.0;
  std::string python;  ///< empty: python3, then /usr/bin/python3 (findPythonWithMatplotlib)
  bool force = false;
};

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot read the file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Writes via a temporary file renamed into place, so a reader never sees half a file.
void writeText(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throw InputError(path.string(), "--out", "cannot write the file");
  }
  fs::rename(tmp, path);
}

// The training set folder with its pushes.csv; InputError when either is missing.
fs::path requireTrainingDir(const std::string& dir) {
  if (!fs::is_directory(dir)) throw InputError(dir, "DIR", "no such training folder (see `singulate train-sequences`)");
  const fs::path csv = fs::path(dir) / "pushes.csv";
  if (!fs::is_regular_file(csv)) throw InputError(csv.string(), "", "the training folder has no pushes.csv");
  return csv;
}

// The paper's evaluation scenarios, whose items the training set must not use.
std::vector<sim::ScenarioSpec> paperScenarios(std::vector<std::string>* files) {
  std::vector<fs::path> paths;
  const fs::path dir = dataPath("scenarios");
  if (fs::is_directory(dir)) {
    for (const auto& entry : fs::directory_iterator(dir)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("paper_", 0) == 0 && entry.path().extension() == ".yaml") paths.push_back(entry.path());
    }
  }
  std::sort(paths.begin(), paths.end());
  std::vector<sim::ScenarioSpec> specs;
  for (const fs::path& p : paths) {
    specs.push_back(sim::loadScenario(p));
    files->push_back("scenarios/" + p.filename().string());
  }
  return specs;
}

std::string modelHash(const fs::path& path) { return fmt::format("{:016x}", decision::fnv1a64(readText(path))); }

int runTrainSequences(const SequencesOptions& o) {
  // Inputs first, then the output folder, then the work.
  if (o.sequences < 1) throw InputError("<cli>", "--sequences", fmt::format("must be at least 1, got {}", o.sequences));
  if (o.start_index < 0) {
    throw InputError("<cli>", "--start-index", fmt::format("must not be negative, got {}", o.start_index));
  }
  const sim::ScenarioSpec base = loadScenarioOrDefault(o.scenario);
  const decision::InteractionConfig config = decision::loadInteractionConfig(o.config);
  const fs::path model_path = decision::likelihoodModelPath(config);
  const perception::LikelihoodModel model = perception::LikelihoodModel::load(model_path.string());
  sim::TrainingSequenceConfig training = o.training;
  std::vector<std::string> excluded_files;
  const std::vector<sim::ScenarioSpec> excluded = paperScenarios(&excluded_files);
  if (training.item_types.empty()) training.item_types = sim::trainingItemTypes(sim::ItemLibrary::shipped(), excluded);
  Problems problems;
  training.validate(&problems);
  for (const sim::ScenarioSpec& s : excluded) {
    for (const sim::ItemCount& c : s.items) {
      if (std::find(training.item_types.begin(), training.item_types.end(), c.type) != training.item_types.end()) {
        problems.add("<cli>", "--item-types",
                     fmt::format("'{}' is used by {}; the training items must be disjoint from them", c.type, s.file));
      }
    }
  }
  problems.throwIfAny();
  prepareOutputDir(o.out, o.force);

  // The command as it can be re-run (the output folder aside, so that two runs into
  // different folders give byte-identical manifests).
  std::string command = fmt::format("singulate train-sequences --sequences {} --seed {}", o.sequences, o.seed);
  if (o.start_index != 0) command += fmt::format(" --start-index {}", o.start_index);
  const sim::TrainingSequenceConfig defaults;
  if (!o.scenario.empty()) command += " --scenario " + o.scenario;
  if (!o.config.empty()) command += " --config " + o.config;
  if (training.min_items != defaults.min_items) command += fmt::format(" --min-items {}", training.min_items);
  if (training.max_items != defaults.max_items) command += fmt::format(" --max-items {}", training.max_items);
  if (training.min_pushes != defaults.min_pushes) command += fmt::format(" --min-pushes {}", training.min_pushes);
  if (training.max_pushes != defaults.max_pushes) command += fmt::format(" --max-pushes {}", training.max_pushes);
  if (training.pile_spread_m != defaults.pile_spread_m) command += fmt::format(" --pile-spread {}", training.pile_spread_m);
  if (!o.training.item_types.empty()) {
    command += fmt::format(" --item-types {}", fmt::join(training.item_types, ","));
  }
  spdlog::info("{} sequences, seed {}, training items: {}", o.sequences, o.seed, fmt::join(training.item_types, ", "));

  // The sequences, each appended to the files as soon as it is done.
  const fs::path out(o.out);
  std::string pushes_csv = perception::trainingCsvHeader() + "\n";
  std::string sequences_csv = "sequence,label,items,item_types,pile_attempts,pile_seed,pushes_planned,pushes_done,segments,end_reason\n";
  std::map<std::string, int> outcomes;
  std::array<int, 2> label_sequences{}, label_evaluated{};
  int skipped = 0, total_pushes = 0, segments = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int n = 0; n < o.sequences; ++n) {
    const int i = o.start_index + n;
    const sim::TrainingSequence seq =
        sim::generateTrainingSequence(base, config, model, training, o.seed, i, sim::ItemLibrary::shipped());
    const std::string item_types = fmt::format("{}", fmt::join(seq.items, "+"));
    int evaluated = 0;
    for (const perception::TrainingPush& p : seq.pushes) {
      pushes_csv += perception::toCsvLine(p) + "\n";
      ++outcomes[p.outcome];
      if (p.evaluated()) {
        ++evaluated;
        ++label_evaluated[static_cast<std::size_t>(p.label)];
      }
    }
    total_pushes += static_cast<int>(seq.pushes.size());
    segments += seq.segments;
    if (seq.skipped) {
      ++skipped;
    } else {
      ++label_sequences[static_cast<std::size_t>(seq.label)];
    }
    std::string reason = seq.end_reason;
    std::replace(reason.begin(), reason.end(), ',', ';');
    sequences_csv += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", i, perception::toString(seq.label),
                                 seq.items.size(), item_types, seq.pile_attempts, seq.pile_seed, seq.pushes_planned,
                                 seq.pushes.size(), seq.segments, reason);
    writeText(out / "pushes.csv", pushes_csv);
    writeText(out / "sequences.csv", sequences_csv);

    // Progress (wall time: logs only, never in the files).
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double rate = wall_s > 0 ? total_pushes / wall_s : 0.0;
    const double eta_s = wall_s / (n + 1) * (o.sequences - n - 1);
    spdlog::info("[{}/{}] {} {} item{}: {}/{} pushes, {} evaluated, {} segment{} ({}) | {:.2f} pushes/s, ETA {:.0f} s",
                 n + 1, o.sequences, perception::toString(seq.label), seq.items.size(), seq.items.size() == 1 ? "" : "s",
                 seq.pushes.size(), seq.pushes_planned, evaluated, seq.segments, seq.segments == 1 ? "" : "s",
                 seq.end_reason, rate, eta_s);
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // The manifest: deterministic (no wall times, no output path).
  ordered_json m;
  m["command"] = command;
  m["seed"] = o.seed;
  m["sequences"] = o.sequences;
  m["start_index"] = o.start_index;
  m["software_version"] = sim::softwareVersion();
  // The build itself: the version string does not change with uncommitted edits, the binary does.
  m["executable_hash"] = modelHash(fs::read_symlink("/proc/self/exe"));
  m["scenario"] = base.name;
  m["config_hash"] = decision::configHash(config);
  m["likelihood_model"] = config.likelihood_model;
  m["likelihood_model_hash"] = modelHash(model_path);
  m["item_types"] = training.item_types;
  m["items_excluded_from"] = excluded_files;
  m["training"] = {{"min_items", training.min_items},         {"max_items", training.max_items},
                   {"min_pushes", training.min_pushes},       {"max_pushes", training.max_pushes},
                   {"max_pile_attempts", training.max_pile_attempts}, {"pile_spread_m", training.pile_spread_m}};
  ordered_json counts;
  counts["sequences_single"] = label_sequences[0];
  counts["sequences_multiple"] = label_sequences[1];
  counts["sequences_skipped"] = skipped;
  counts["segments"] = segments;
  counts["pushes"] = total_pushes;
  counts["evaluated_single"] = label_evaluated[0];
  counts["evaluated_multiple"] = label_evaluated[1];
  counts["outcomes"] = outcomes;
  m["counts"] = counts;
  writeText(out / "manifest.json", m.dump(2) + "\n");
  spdlog::info("{} pushes in {:.0f} s wall ({:.2f} pushes/s) -> {}", total_pushes, wall_s,
               wall_s > 0 ? total_pushes / wall_s : 0.0, o.out);
  fmt::print("{}\n", counts.dump());
  return 0;
}

int runFit(const FitOptions& o) {
  const fs::path csv = requireTrainingDir(o.dir);
  if (o.bins < 1 || o.bins > 1000) throw InputError("<cli>", "--bins", fmt::format("must be in [1, 1000], got {}", o.bins));
  if (fs::exists(o.out) && !o.force) {
    throw InputError(o.out, "--out", "exists; pass --force to overwrite it");
  }
  perception::LikelihoodModel prototype(o.bins);
  if (const auto feature = perception::parseEvidenceFeature(o.feature)) {
    prototype.feature = *feature;
  } else {
    throw InputError("<cli>", "--feature", fmt::format("expected dense_score or single_motion, got '{}'", o.feature));
  }
  const std::vector<perception::TrainingPush> pushes = perception::loadTrainingCsv(csv.string());
  perception::FitCounts c;
  const perception::LikelihoodModel model = perception::fitLikelihood(pushes, prototype, &c);

  // The header says how the model was made.
  std::string generated_by = "(no manifest.json)";
  std::string set_seed = "?";
  std::string set_build = "not recorded";
  const fs::path manifest_path = fs::path(o.dir) / "manifest.json";
  if (fs::is_regular_file(manifest_path)) {
    try {
      const auto manifest = nlohmann::json::parse(readText(manifest_path));
      generated_by = manifest.at("command").get<std::string>();
      set_seed = std::to_string(manifest.at("seed").get<std::uint64_t>());
      if (manifest.contains("executable_hash")) set_build = manifest.at("executable_hash").get<std::string>();
    } catch (const nlohmann::json::exception& e) {
      throw InputError(manifest_path.string(), "", fmt::format("not a training manifest: {}", e.what()));
    }
  }
  int sequences = 0;
  {
    std::vector<int> seen;
    for (const auto& p : pushes) {
      if (std::find(seen.begin(), seen.end(), p.sequence) == seen.end()) seen.push_back(p.sequence);
    }
    sequences = static_cast<int>(seen.size());
  }
  const std::string header = fmt::format(
      "Likelihood model (paper Sec. V-D) fitted from simulated training pushes.\n"
      "Made by: singulate fit-likelihood {} --out {} --bins {} --feature {}   (singulate {})\n"
      "Training set: {}/pushes.csv, generated by: {}   (seed {}, executable hash {})\n"
      "{} sequences, {} pushes. Histogram examples (evaluated pushes):\n"
      "  small motion: single {}, multiple {}\n"
      "  large motion: single {}, multiple {}\n"
      "Kept out: topology change {}, no motion {}, no transform {}.\n"
      "Feature, motion split and smoothing: below (LikelihoodModel, src/perception/likelihood_model.h).",
      o.dir, o.out, o.bins, o.feature, sim::softwareVersion(), o.dir, generated_by, set_seed, set_build, sequences, pushes.size(),
      c.used[0][0], c.used[0][1], c.used[1][0], c.used[1][1], c.topology_change, c.no_motion, c.no_transform);
  model.save(o.out, header);
  fmt::print("small motion: single {}, multiple {}; large motion: single {}, multiple {}; kept out: topology change {}, "
             "no motion {}, no transform {}\n-> {}\n",
             c.used[0][0], c.used[0][1], c.used[1][0], c.used[1][1], c.topology_change, c.no_motion, c.no_transform,
             o.out);
  return 0;
}

std::string formatThreshold(double log_t) {
  return std::isinf(log_t) ? (log_t > 0 ? "inf" : "0") : fmt::format("{:.6g}", std::exp(log_t));
}

int runRoc(const RocOptions& o) {
  const fs::path csv = requireTrainingDir(o.dir);
  if (o.max_pushes < 1) throw InputError("<cli>", "--max-pushes", fmt::format("must be at least 1, got {}", o.max_pushes));
  if (!(o.threshold > 0)) throw InputError("<cli>", "--threshold", fmt::format("must be positive, got {}", o.threshold));
  const perception::LikelihoodModel model = perception::LikelihoodModel::load(o.model);
  const std::vector<perception::TrainingPush> pushes = perception::loadTrainingCsv(csv.string());
  prepareOutputDir(o.out, o.force);
  const std::vector<perception::SequenceEvidence> evidence = perception::accumulateSequences(pushes, model);

  // One curve per push count over the sequences with at least that many evaluated pushes.
  std::string roc_csv = "push_count,threshold,tpr,fpr\n";
  std::string auc_csv = "push_count,single_segments,multiple_segments,auc,threshold,tpr_at_threshold,fpr_at_threshold\n";
  fmt::print("model {} on {} ({} segments: runs of pushes on one target)\n", o.model, o.dir, evidence.size());
  fmt::print("pushes  single  multiple  AUC     TPR@r={}  FPR@r={}\n", o.threshold, o.threshold);
  const double log_threshold = std::log(o.threshold);
  for (int k = 1; k <= o.max_pushes; ++k) {
    std::vector<double> single, multiple;
    for (const perception::SequenceEvidence& s : evidence) {
      if (static_cast<int>(s.log_ratio_after.size()) < k) continue;
      (s.label == PileLabel::kSingle ? single : multiple).push_back(s.log_ratio_after[static_cast<std::size_t>(k - 1)]);
    }
    if (single.empty() || multiple.empty()) {
      spdlog::warn("{} evaluated push{}: {} single and {} multiple segments; no ROC curve", k, k == 1 ? "" : "es",
                   single.size(), multiple.size());
      continue;
    }
    for (const perception::RocPoint& p : perception::rocCurve(single, multiple)) {
      roc_csv += fmt::format("{},{},{:.6f},{:.6f}\n", k, formatThreshold(p.threshold), p.tpr, p.fpr);
    }
    const double auc = perception::rocAuc(single, multiple);
    const perception::RocPoint at = perception::rocPoint(single, multiple, log_threshold);
    auc_csv += fmt::format("{},{},{},{:.4f},{},{:.4f},{:.4f}\n", k, single.size(), multiple.size(), auc, o.threshold,
                           at.tpr, at.fpr);
    fmt::print("{:>6}  {:>6}  {:>8}  {:.4f}  {:>8.3f}  {:>8.3f}\n", k, single.size(), multiple.size(), auc, at.tpr,
               at.fpr);
  }
  // The model's fit to these rows, comparable across bin counts (choosing --bins).
  const double log_likelihood = perception::meanLogLikelihood(pushes, model);
  const int evaluated = static_cast<int>(
      std::count_if(pushes.begin(), pushes.end(), [](const perception::TrainingPush& p) { return p.evaluated(); }));
  fmt::print("mean log-likelihood of the {} evaluated pushes: {:.4f} nats per push ({} bins)\n", evaluated,
             log_likelihood, model.bins());
  // Each push's own evidence: how often it points the right way.
  const perception::PushEvidenceRates rates = perception::pushEvidenceRates(pushes, model);
  std::string evidence_csv = "label,evaluated_pushes,ratio_above_1,fraction_above_1\n";
  for (const PileLabel label : {PileLabel::kSingle, PileLabel::kMultiple}) {
    const auto i = static_cast<std::size_t>(label);
    evidence_csv += fmt::format("{},{},{},{:.4f}\n", perception::toString(label), rates.evaluated[i],
                                rates.ratio_above_one[i], rates.fractionAboveOne(label));
  }
  fmt::print("per-push ratio above 1: single {} of {} ({:.3f}), multiple {} of {} ({:.3f})\n",
             rates.ratio_above_one[0], rates.evaluated[0], rates.fractionAboveOne(PileLabel::kSingle),
             rates.ratio_above_one[1], rates.evaluated[1], rates.fractionAboveOne(PileLabel::kMultiple));
  const fs::path out(o.out);
  writeText(out / "evidence.csv", evidence_csv);
  writeText(out / "roc.csv", roc_csv);
  writeText(out / "auc.csv", auc_csv);
  writeText(out / "likelihood.csv", fmt::format("evaluated_pushes,bins,mean_log_likelihood\n{},{},{:.6f}\n", evaluated,
                                                model.bins(), log_likelihood));

  // The figure (Fig. 7 analogue) by the matplotlib script.
  const fs::path script = dataPath("tools/plot_roc.py");
  const std::string title = fmt::format("{} on {}", fs::path(o.model).filename().string(), o.dir);
  const std::string args =
      fmt::format("{} {} {} {} --title {}", shellQuote(script.string()), shellQuote((out / "roc.csv").string()),
                  shellQuote((out / "auc.csv").string()), shellQuote((out / "roc.png").string()), shellQuote(title));
  const std::optional<std::string> python = findPythonWithMatplotlib(o.python);
  if (!python) {
    spdlog::warn("roc.png not drawn: no {} with matplotlib found (Debian: apt-get install python3-matplotlib); "
                 "the CSVs are written. Draw it later with:\n  python3 {}",
                 o.python.empty() ? "python3" : o.python, args);
    fmt::print("-> {}/roc.csv, auc.csv, likelihood.csv, evidence.csv\n", o.out);
  } else if (runShell(shellQuote(*python) + " " + args + " 1>&2") != 0) {
    spdlog::warn("drawing roc.png failed; run: {} {}", *python, args);
    fmt::print("-> {}/roc.csv, auc.csv, likelihood.csv, evidence.csv\n", o.out);
  } else {
    fmt::print("-> {}/roc.csv, auc.csv, likelihood.csv, evidence.csv, roc.png\n", o.out);
  }
  return 0;
}

}  // namespace

void addTrainingCommands(CLI::App& app, Run* run) {
  auto s = std::make_shared<SequencesOptions>();
  CLI::App* seq = app.add_subcommand("train-sequences", "Generate labelled push sequences for the likelihood model");
  seq->add_option("--sequences", s->sequences, "number of sequences; even indices single piles, odd multiple (default 200)");
  seq->add_option("--seed", s->seed, "seed of the training set (default 1)");
  seq->add_option("--start-index", s->start_index,
                  "first sequence index (default 0); sequence i depends only on (seed, i), so folders of "
                  "consecutive index ranges concatenate into one set (run them in parallel)");
  seq->add_option("--out", s->out, "output folder: pushes.csv, sequences.csv, manifest.json")->required();
  seq->add_option("--scenario", s->scenario, "scenario giving table, robot, camera, physics (default: embedded default)")
      ->check(CLI::ExistingFile);
  seq->add_option("--config", s->config, "interaction config YAML for perception and push planning (default: defaults)")
      ->check(CLI::ExistingFile);
  seq->add_option("--min-items", s->training.min_items, "multi-item piles: fewest items (default 2)");
  seq->add_option("--max-items", s->training.max_items, "multi-item piles: most items (default 6)");
  seq->add_option("--min-pushes", s->training.min_pushes, "pushes per sequence, fewest (default 5)");
  seq->add_option("--max-pushes", s->training.max_pushes, "pushes per sequence, most (default 12)");
  seq->add_option("--pile-spread", s->training.pile_spread_m, "spawn disc radius, metres (default 0.01)");
  seq->add_option("--item-types", s->training.item_types,
                  "training item types (default: every type no scenarios/paper_*.yaml uses)")
      ->delimiter(',');
  seq->add_flag("--force", s->force, "write into an existing non-empty folder");
  seq->callback([run, s] { *run = [s] { return runTrainSequences(*s); }; });

  auto f = std::make_shared<FitOptions>();
  CLI::App* fit = app.add_subcommand("fit-likelihood", "Fit the histogram likelihood model from a training set");
  fit->add_option("DIR", f->dir, "training folder (train-sequences --out)")->required();
  fit->add_option("--out", f->out, "model YAML to write")->required();
  fit->add_option("--bins", f->bins, "score bins (default 10)");
  fit->add_option("--feature", f->feature,
                  "what the histograms count: dense_score (the paper's, default) or single_motion");
  fit->add_flag("--force", f->force, "overwrite an existing model file");
  fit->callback([run, f] { *run = [f] { return runFit(*f); }; });

  auto r = std::make_shared<RocOptions>();
  CLI::App* roc = app.add_subcommand(
      "roc", "ROC curves of 'single iff accumulated ratio >= t' after 1..5 evaluated pushes (paper Fig. 7)");
  roc->add_option("DIR", r->dir, "training folder to evaluate on (held out: another seed than the model's)")->required();
  roc->add_option("--model", r->model, "likelihood model YAML")->required()->check(CLI::ExistingFile);
  roc->add_option("--out", r->out, "output folder: roc.csv, auc.csv, likelihood.csv, roc.png")->required();
  roc->add_option("--max-pushes", r->max_pushes, "largest push count (default 5)");
  roc->add_option("--threshold", r->threshold, "ratio threshold marked on the curves (default 6, the paper's r)");
  roc->add_option("--python", r->python, "python interpreter with matplotlib for roc.png (default: python3, then /usr/bin/python3)");
  roc->add_flag("--force", r->force, "write into an existing non-empty folder");
  roc->callback([run, r] { *run = [r] { return runRoc(*r); }; });
}

}  // namespace singulate::cli
