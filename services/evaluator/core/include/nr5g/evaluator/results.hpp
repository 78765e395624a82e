// Where a run's files go: results/<run>/<scenario>/ for what does not depend
// on the profile (ground truth), results/<run>/<scenario>/<profile>/ for
// every estimate.
#pragma once

#include <string>

namespace nr5g::eval {

struct ResultsLayout {
  std::string run_dir;   // e.g. results/20261213-081500
  std::string scenario;  // e.g. paper_fr1
  std::string profile;   // default | paper

  std::string scenario_dir() const { return run_dir + "/" + scenario; }
  std::string profile_dir() const { return scenario_dir() + "/" + profile; }
  std::string ground_truth_tum() const { return scenario_dir() + "/ground_truth.tum"; }
  /// NAME.tum of an estimate, e.g. estimate_tum("ue_fix").
  std::string estimate_tum(const std::string& name) const { return profile_dir() + "/" + name + ".tum"; }
};

}  // namespace nr5g::eval
