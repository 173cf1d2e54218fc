// prehend: where to grasp an object. Exit codes: 0 success, 1 runtime failure, 2 bad usage or
// unusable input; errors are one line on stderr.
#include "prehend/cli/commands.h"
#include "prehend/error.h"

#include <algorithm>
#include <iostream>
#include <string>

namespace {
// Errors are one line: fold any newline a library put into a message.
std::string one_line(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  std::replace(text.begin(), text.end(), '\r', ' ');
  return text;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"prehend: where to grasp an object"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "prehend 0.1.0");
  prehend::cli::add_info_command(app);
  prehend::cli::add_db_command(app);
  prehend::cli::add_serve_command(app);
  prehend::cli::add_synth_command(app);
  prehend::cli::add_recognize_commands(app);
  prehend::cli::add_comfort_command(app);
  prehend::cli::add_predict_command(app);
  prehend::cli::add_describe_command(app);
  prehend::cli::add_plan_hand_command(app);
  prehend::cli::add_train_command(app);
  prehend::cli::add_evaluate_command(app);
  prehend::cli::add_batch_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "prehend: " << one_line(e.what()) << " (see prehend --help)\n";
    return 2;
  } catch (const prehend::InputError& e) {
    std::cerr << "prehend: " << one_line(e.what()) << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "prehend: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "prehend: internal error: " << one_line(e.what()) << "\n";
    return 1;
  }
  return 0;
}
