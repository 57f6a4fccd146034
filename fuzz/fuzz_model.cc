// libFuzzer harness: a likelihood model file, loaded and asked for ratios.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "common/error.h"
#include "perception/likelihood_model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto model = singulate::perception::LikelihoodModel::fromYaml(text, "<fuzz>");
    // An accepted model gives a finite, positive ratio everywhere.
    for (double score : {0.0, 0.5, 0.97, 1.0}) {
      for (auto motion : {singulate::perception::MotionClass::kSmall, singulate::perception::MotionClass::kLarge}) {
        const double r = model.ratio(score, motion);
        if (!(std::isfinite(r) && r > 0)) throw std::logic_error("accepted model gives a ratio that is not finite");
      }
    }
    const double levels = model.levelsRatio(0.01);
    if (!(std::isfinite(levels) && levels > 0)) throw std::logic_error("accepted model gives a bad levels ratio");
    for (double split_gain : {0.0, 0.002, 0.5}) {
      const double r = model.pushRatio({0.97, 0.9, split_gain}, singulate::perception::MotionClass::kLarge);
      if (!(std::isfinite(r) && r > 0)) throw std::logic_error("accepted model gives a bad per-push ratio");
    }
  } catch (const singulate::InputError&) {
  }
  return 0;
}
