#include "cli/common.hpp"

#include <iostream>
#include <new>

namespace adam::cli {

int parse_args(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << app.get_name() << ": " << e.what() << "\n(run with --help for usage)\n";
    return kExitUsage;
  }
  return -1;
}

int guarded(const std::string& command, const std::function<int()>& body) {
  try {
    return body();
  } catch (const ValidationError& e) {
    std::cerr << e.what() << "\n";
    return kExitFailure;
  } catch (const ParseError& e) {
    std::cerr << e.what() << "\n";
    return kExitUsage;
  } catch (const std::invalid_argument& e) {
    std::cerr << "adam " << command << ": " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::bad_alloc&) {
    std::cerr << "adam " << command << ": out of memory\n";
    return kExitFailure;
  } catch (const std::exception& e) {
    std::cerr << "adam " << command << ": " << e.what() << "\n";
    return kExitFailure;
  }
}

ScriptSpec load_script(const std::string& path, bool debug) {
  ParseOptions options;
  if (debug) options.trace = &std::cerr;
  const std::string text = read_script_file(path, options.limits.max_file_bytes);
  return parse_script(text, path, options);
}

}  // namespace adam::cli
