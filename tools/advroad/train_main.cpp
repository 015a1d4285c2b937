// advroad-train: `advroad train`, a program of its own because it links libtorch.
#include "cli_common.hpp"

int main(int argc, char** argv) {
  using namespace advroad::cli;
  CLI::App app{"advroad train: train the neural-network discriminating kernel (SPEC section 6) with libtorch"};
  Action action;
  configure_train_command(app, action);
  return parse_and_run(app, action, argc, argv, "advroad train");
}
