#include "mpc/terminal_set.hpp"

#include <limits>
#include <map>

#include "model/error.hpp"

namespace advroad::mpc {
namespace {

struct Registration {
  std::string name;
  TerminalFactory factory;
  bool needs_network = false;
};

// Registration order is kept: it is the order of terminal_names() and of the CLI help.
std::vector<std::unique_ptr<Registration>>& registry() {
  static std::vector<std::unique_ptr<Registration>> entries = [] {
    std::vector<std::unique_ptr<Registration>> builtin;
    auto add = [&](const char* name, TerminalFactory factory, bool needs_network) {
      builtin.push_back(std::make_unique<Registration>(Registration{name, std::move(factory), needs_network}));
    };
    add("none", make_no_terminal, false);
    add("zero-velocity", make_zero_velocity_terminal, false);
    add("dd-fixed", make_dd_fixed_terminal, false);
    add("dd-adaptive", make_dd_adaptive_terminal, false);
    add("nndk-adaptive", make_nndk_adaptive_terminal, true);
    add("dd-envelope", make_dd_envelope_terminal, false);
    return builtin;
  }();
  return entries;
}

Registration* find(std::string_view name) {
  for (auto& entry : registry())
    if (entry->name == name) return entry.get();
  return nullptr;
}

}  // namespace

double TerminalSet::speed_bound(const TerminalChoice&, double, const LaneWidths&) const {
  return std::numeric_limits<double>::infinity();
}

void register_terminal_set(const std::string& name, TerminalFactory factory, bool needs_network) {
  if (Registration* existing = find(name)) {
    existing->factory = std::move(factory);
    existing->needs_network = needs_network;
    return;
  }
  registry().push_back(std::make_unique<Registration>(Registration{name, std::move(factory), needs_network}));
}

std::vector<std::string> registered_terminal_sets() {
  std::vector<std::string> names;
  for (const auto& entry : registry()) names.push_back(entry->name);
  return names;
}

const std::string* find_terminal_set(std::string_view name) {
  const Registration* entry = find(name);
  return entry ? &entry->name : nullptr;
}

bool terminal_set_needs_network(std::string_view name) {
  const Registration* entry = find(name);
  return entry && entry->needs_network;
}

std::unique_ptr<TerminalSet> make_terminal_set(std::string_view name, const TerminalSetup& setup) {
  const Registration* entry = find(name);
  if (!entry) {
    std::string valid;
    for (const std::string& n : registered_terminal_sets()) valid += (valid.empty() ? "" : ", ") + n;
    throw InputError("unknown terminal constraint '" + std::string(name) + "' (valid: " + valid + ")");
  }
  return entry->factory(setup);
}

}  // namespace advroad::mpc
