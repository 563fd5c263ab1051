#pragma once

#include <string>
#include <vector>

#include "nn_sa/procedure.h"

namespace bladepath::nn_sa {

// A reading: one documented alternative to the default reading of a passage
// the paper leaves open (docs/nn_sa.md, "Readings"). Each is the default
// with one thing changed.
struct Reading {
  std::string name;
  std::string doc;
  // Its own settings (nn_sa.<key>), accepted with this reading only.
  std::vector<std::string> settings;
};

// The default reading: every loop one MATLAB ode45 call.
inline constexpr const char* kDefaultReading = "ode45";

const std::vector<Reading>& Readings();
std::vector<std::string> ReadingNames();

// Sets the fields of `options` that reading `name` changes from the default;
// throws InputError naming nn_sa.reading for an unknown name.
void ApplyReading(const std::string& name, ProcedureOptions* options);

}  // namespace bladepath::nn_sa
